"""libpowderbenchGranular.so loads through `libs (...)` in controlDict (the solver only
warns when it cannot, notes/openfoam.md "Running")."""

import pytest

import foamutil as fu

pytestmark = [pytest.mark.solver]


def test_library_loads(tmp_path):
    case = fu.write_mesh_case(tmp_path / "case", cells=(4, 4, 1))
    cd = case / "system" / "controlDict"
    cd.write_text(cd.read_text() + 'libs ("libpowderbenchGranular.so");\n'
                  "DebugSwitches { powderbenchGranular 1; }\n")
    fu.run_foam(["blockMesh"], case)
    run = fu.run_foam([fu.BUILD_BIN / "pbReconstructCheck"], case, timeout=60)
    assert "could not load" not in run.log.lower(), fu.tail(run.log)
    # The switch is registered by the library's static initialisation: listed with its
    # value, not "(unregistered)", only if the library was really loaded.
    assert "powderbenchGranular 1;" in run.log, fu.tail(run.log)
    assert "powderbenchGranular (unregistered)" not in run.log
