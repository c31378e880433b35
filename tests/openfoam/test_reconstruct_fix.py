"""fvc::reconstruct of a uniform flux must return the uniform velocity (1e-12 relative)
on any mesh (shared notes/openfoam.md, "Critical": Debian's v1912 built by GCC 12 -O3
aliases a temporary in `inv(...) & surfaceSum(SfHat*ssf)`; the project compiles with
-D__restrict__=). pbReconstructCheck is built with the fix, pbReconstructCheckUnfixed
from the same source without it, to show the check can fail."""

import re

import pytest

import foamutil as fu

pytestmark = [pytest.mark.solver]

TOL = 1e-12
U0 = "(1 2 0)"
TRAPEZOID = (0.3, 0.7)  # top edge of a unit square shrunk: side walls slanted ~16.7 deg
CARTESIAN = (0.0, 1.0)


def max_rel_error(exe: str, case) -> float:
    run = fu.run_foam([fu.BUILD_BIN / exe, "-U0", U0], case, timeout=60, log_name=exe)
    m = re.search(rf"^maxRelError ({fu.FLOAT})[ \t]*$", run.log, flags=re.M)
    assert m, f"no maxRelError line in {run.log_path}:\n{fu.tail(run.log)}"
    print(f"{exe}: {m.group(0)}  ({run.seconds:.1f} s)")
    return float(m.group(1))


@pytest.fixture(scope="module")
def trapezoid_case(tmp_path_factory):
    case = fu.write_mesh_case(tmp_path_factory.mktemp("trapezoid"), x_top=TRAPEZOID,
                              cells=(15, 20, 1))
    fu.run_foam(["blockMesh"], case)
    return case


@pytest.fixture(scope="module")
def cartesian_case(tmp_path_factory):
    case = fu.write_mesh_case(tmp_path_factory.mktemp("cartesian"), x_top=CARTESIAN,
                              cells=(15, 20, 1))
    fu.run_foam(["blockMesh"], case)
    return case


def test_fixed_build_exact_on_trapezoid(trapezoid_case):
    err = max_rel_error("pbReconstructCheck", trapezoid_case)
    assert err < TOL, f"fixed build: reconstruct error {err:g} on a trapezoid mesh"


def test_unfixed_build_shows_defect_on_trapezoid(trapezoid_case):
    """Documents that the regression check can fail: the same source built without
    -D__restrict__= gets the reconstruction wrong on slanted faces."""
    err = max_rel_error("pbReconstructCheckUnfixed", trapezoid_case)
    assert err > 1e-3, (f"unfixed build reconstructs within {err:g}: the defect does not "
                        "reproduce (compiler changed?); the check no longer proves the fix")


@pytest.mark.parametrize("exe", ["pbReconstructCheck", "pbReconstructCheckUnfixed"])
def test_both_builds_exact_on_cartesian(cartesian_case, exe):
    err = max_rel_error(exe, cartesian_case)
    assert err < TOL, f"{exe}: reconstruct error {err:g} on a Cartesian mesh"
