"""The input manifest and the one currency rule (runs/manifest.py, runs/archive.py).

No solver runs here: every engine's inputs are written again into scratch folders by its
own writers, which need neither OpenFOAM nor LIGGGHTS. The manifests' completeness against
what the solvers really open is checked in tests/openfoam/test_manifest_complete.py."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from powderbench import engines
from powderbench.runs import archive, manifest, provenance
from powderbench.runs.record import RunRecord
from powderbench.scenes import load_scene, scene_hash, shipped_scenes

REPO = Path(__file__).resolve().parents[2]

#: derived values as the runners record them (any values do: the writers only format them)
DERIVED = {"continuum": {"fill_top_m": 0.1, "fill_bottom_m": 0.02, "initial_mass_kg": 0.25},
           "dem": {"step0": 12345, "inserted": 2000}, "analytic": {}}


# ------------------------------------------------------------------ the C++ identity
def test_cpp_comments_and_whitespace_do_not_count_but_code_and_strings_do():
    code = 'scalar x = 2*y; // why\n/* a block\n comment */ Info<< "a // b" << x;\n'
    assert manifest.cpp_without_comments(code) == \
        manifest.cpp_without_comments('scalar x = 2*y;\n\n   Info<< "a // b"   << x;')
    assert manifest.cpp_without_comments(code) != manifest.cpp_without_comments(
        code.replace("2*y", "3*y"))
    assert '"a // b"' in manifest.cpp_without_comments(code)


def test_a_tree_hash_ignores_paths_comments_and_make_files(tmp_path):
    tree = tmp_path / "lib"
    (tree / "Make").mkdir(parents=True)
    (tree / "model").mkdir()
    (tree / "model" / "a.C").write_text("int f() { return 1; }\n")
    (tree / "b.H").write_text("#define B 2\n")
    (tree / "Make" / "files").write_text("model/a.C\nLIB = x\n")
    (tree / "Make" / "options").write_text("EXE_INC = -I.\n")
    before = manifest.source_tree_hash(tree)
    (tree / "other").mkdir()
    shutil.move(tree / "model" / "a.C", tree / "other" / "a.C")
    (tree / "Make" / "files").write_text("other/a.C\nLIB = x\n")
    (tree / "b.H").write_text("// the value of B\n#define B 2\n")
    assert manifest.source_tree_hash(tree) == before
    (tree / "Make" / "options").write_text("EXE_INC = -I. -O0\n")
    assert manifest.source_tree_hash(tree) != before


def test_command_text_keeps_what_a_run_computes_not_how_it_was_launched():
    a = manifest.command_text(["/usr/bin/mpirun", "-np", "2", "--oversubscribe",
                               "--allow-run-as-root", "/usr/bin/stdbuf", "-oL", "-eL",
                               "/usr/bin/liggghts", "-in", "in.main", "-var", "seg", "0"])
    assert a == "mpirun -np 2 --oversubscribe liggghts -in in.main -var seg 0"


@pytest.mark.parametrize("change, named", [
    (lambda m: m["files"].__setitem__("system/controlDict", "0"), "input file system/controlDict"),
    (lambda m: m["files"].pop("0/p"), "input file 0/p is no longer written"),
    (lambda m: m["commands"].append("reconstructPar"), "command line 2"),
    (lambda m: m["derived"].__setitem__("step0", 2), "derived value step0"),
    (lambda m: m["solver"]["packages"].__setitem__("openfoam", "2"), "Debian package openfoam"),
    (lambda m: m["solver"]["sources"].__setitem__("lib.so", "2"), "project-built solver code lib.so"),
    (lambda m: m.__setitem__("reader", 2), "reader version"),
])
def test_difference_names_what_changed(change, named):
    old = {"files": {"system/controlDict": "1", "0/p": "1"}, "commands": ["blockMesh"],
           "derived": {"step0": 1}, "solver": {"packages": {"openfoam": "1"},
                                               "sources": {"lib.so": "1"}}, "reader": 1}
    new = json.loads(json.dumps(old))
    assert manifest.difference(old, new) == ""
    change(new)
    assert named in manifest.difference(old, new)


# ----------------------------------------------------------------- runs of each engine
def _shipped_runs() -> list[tuple[str, str, object]]:
    """(engine, level, variant name, variant scene) of every run the shipped scenes ask."""
    out = []
    for path in shipped_scenes():
        scene = load_scene(path)
        for name in engines.NAMES:
            engine = engines.get(name)
            if engine.not_applicable(scene):
                continue
            for variant, vscene in engine.variant_scenes(scene):
                out.append((name, scene.name, variant, vscene))
    return out


def _record(engine: str, scene_name: str, variant: str, vscene, level: str = "smoke") -> RunRecord:
    rec = RunRecord(scene=scene_name, scene_hash=scene_hash(vscene), engine=engine,
                    engine_version="", level=level, code_hash="", variant=variant or None,
                    status="complete")
    rec.scene_file_hash = provenance.scene_file_hash(scene_name)   # as a run stamps it
    rec.inputs = {"derived": DERIVED[engine]}
    if engine == "continuum" and variant and variant.rsplit("_", 1)[-1] in ("gravity", "flux"):
        rec.extra["vibration_model"] = "sinusoidal_gravity" if variant.endswith("gravity") \
            else "wall_heat_flux"
    rec.inputs = engines.get(engine).input_manifest(vscene, rec)
    return rec


def test_every_shipped_run_written_again_is_current():
    runs = _shipped_runs()
    assert {e for e, *_ in runs} == {"continuum", "dem", "analytic"}
    for engine, scene_name, variant, vscene in runs:
        rec = _record(engine, scene_name, variant, vscene)
        assert archive.currency(rec) == "", (engine, scene_name, variant)


def test_a_changed_package_version_stales_that_engines_runs_only():
    for engine, scene_name, variant, vscene in _shipped_runs()[:12]:
        rec = _record(engine, scene_name, variant, vscene)
        packages = rec.inputs["solver"]["packages"]
        if not packages:
            continue
        name = sorted(packages)[0]
        packages[name] = "0.0-older"
        why = archive.currency(rec)
        assert f"Debian package {name}" in why and "0.0-older" in why, why


_MANIFESTS_SCRIPT = r"""
import json, sys
from powderbench import engines
from powderbench.runs.record import RunRecord
from powderbench.scenes import load_scene, scene_hash, shipped_scenes
derived = json.loads(sys.argv[1])
out = {}
for path in shipped_scenes():
    scene = load_scene(path)
    for name in engines.NAMES:
        engine = engines.get(name)
        if engine.not_applicable(scene):
            continue
        for variant, vscene in engine.variant_scenes(scene)[:1]:   # one run a scene: enough
            rec = RunRecord(scene=scene.name, scene_hash=scene_hash(vscene), engine=name,
                            engine_version="", level="smoke", code_hash="",
                            variant=variant or None, status="complete")
            rec.inputs = {"derived": derived[name]}
            if name == "continuum" and variant.endswith(("gravity", "flux")):
                rec.extra["vibration_model"] = ("sinusoidal_gravity" if variant.endswith("gravity")
                                                else "wall_heat_flux")
            m = engine.input_manifest(vscene, rec)
            m.pop("scene")
            out[f"{name}/{scene.name}/{variant}"] = m
print(json.dumps(out))
"""


def _manifests_of(checkout: Path) -> dict:
    proc = subprocess.run([sys.executable, "-c", _MANIFESTS_SCRIPT, json.dumps(DERIVED)],
                          cwd=checkout, env={"PYTHONPATH": str(checkout), "PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def copies(tmp_path_factory):
    """The checkout's sources copied twice: as they are, and edited (a refactor in each
    engine package, a C++ file moved, one scene value changed)."""
    def copy(name: str) -> Path:
        root = tmp_path_factory.mktemp(name)
        for part in ("powderbench", "openfoam", "scenes", "powders", "scripts"):
            shutil.copytree(REPO / part, root / part,
                            ignore=shutil.ignore_patterns("__pycache__", "lnInclude", "linux64*"))
        return root
    return copy("as-is"), copy("edited")


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, (path, old)
    path.write_text(text.replace(old, new))


def test_refactors_and_a_moved_cpp_file_stale_nothing_and_a_scene_value_only_its_runs(copies):
    plain, edited = copies
    pkg = edited / "powderbench"
    # a comment and a renamed local variable in a module of each engine package
    _edit(pkg / "continuum/case.py", "    alpha = spec.scene.fill.solids_fraction\n",
          "    # the fill's solids fraction\n    fill_alpha = spec.scene.fill.solids_fraction\n"
          "    alpha = fill_alpha\n")
    _edit(pkg / "dem/inputs.py", "    steps_total = max(1, round(plan.target_s / plan.dt_s))\n",
          "    # whole steps of the main phase\n    n_steps = max(1, round(plan.target_s / plan.dt_s))\n"
          "    steps_total = n_steps\n")
    _edit(pkg / "analytic/engine.py", "    law = beverloo.law(scene)\n    depth =",
          "    # the law of the scene's opening\n    the_law = beverloo.law(scene)\n"
          "    law = the_law\n    depth =")
    # a C++ model file moved within its library (Make/files follows it)
    lib = edited / "openfoam/src/powderbenchGranular"
    (lib / "moved").mkdir()
    shutil.move(lib / "cohesion/terminalVelocity.C", lib / "moved/terminalVelocity.C")
    _edit(lib / "Make/files", "cohesion/terminalVelocity.C", "moved/terminalVelocity.C")
    # one value in one scene file
    _edit(edited / "scenes/slot_hopper.toml", "solid_density_kg_m3 = 2500.0",
          "solid_density_kg_m3 = 2510.0")
    before, after = _manifests_of(plain), _manifests_of(edited)
    assert before.keys() == after.keys()
    changed = sorted(k for k in before if manifest.difference(before[k], after[k]))
    assert changed and all("/slot_hopper/" in k for k in changed), changed
    assert {k.split("/")[0] for k in changed} == {"continuum", "dem", "analytic"}
    for key in changed:
        assert manifest.difference(before[key], after[key]).startswith("input file "), key


def test_a_rung_at_a_level_the_scene_file_lacks_is_checked_against_its_recorded_scene():
    """A trade-off rung runs at a level of its own (max_courant_0) that the shipped scene
    does not define: read without the study, its inputs are written again from the scene its
    run.json recorded (found by a report that lists every level's runs)."""
    from powderbench.tradeoff.rungs import knob_rungs
    scene = load_scene("conical_hopper")
    rung = next(r for r in knob_rungs(scene, "continuum") if r.level_name not in scene.levels)
    rec = _record("continuum", scene.name, "", rung.scene, level=rung.level_name)
    from powderbench.scenes import loading
    loading._HASHED.clear()          # a report's process: the study built no scene
    assert archive.currency(rec) == ""
    rec.inputs["files"]["system/controlDict"] = "0"
    assert archive.currency(rec).startswith("input file system/controlDict")


def test_a_recorded_scene_with_a_key_an_older_schema_left_unset_still_validates():
    """Runs migrated from older commits recorded their scene with every key, unset ones as
    None (powder.size_distribution, gone since): they are left out as the scene hash does."""
    from powderbench.tradeoff.rungs import knob_rungs
    scene = load_scene("conical_hopper")
    rung = next(r for r in knob_rungs(scene, "continuum") if r.level_name not in scene.levels)
    rec = _record("continuum", scene.name, "", rung.scene, level=rung.level_name)
    rec.inputs["scene"]["powder"]["size_distribution"] = None
    from powderbench.scenes import loading
    loading._HASHED.clear()
    assert archive.currency(rec) == ""
