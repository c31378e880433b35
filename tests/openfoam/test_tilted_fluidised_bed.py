"""The stock RAS fluidisedBed tutorial of twoPhaseEulerFoam v1912 with one side wall
tilted by 6 degrees (a non-Cartesian mesh), 200 time steps: the project's build
(-D__restrict__=) runs and keeps alpha.particles within [0, alphaMax]; Debian's packaged
solver fails (shared notes/openfoam.md, "Critical"). Full tutorial mesh, 30 x 200 cells:
about 10 s for the project's build, under a second for the packaged crash."""

import math
import re
import shutil

import pytest

import foamutil as fu

pytestmark = [pytest.mark.solver]

TUTORIAL = "multiphase/twoPhaseEulerFoam/RAS/fluidisedBed"
TILT_DEG = 6.0
N_STEPS = 200
ALPHA_TOL = 1e-6
SOLVER_TIMEOUT = 300


def tilt_right_wall(block_mesh_dict, degrees):
    """Move the top vertices of the right wall (max x, max y) outwards in x by
    tan(degrees) * height. Returns the new top x."""
    text = block_mesh_dict.read_text()
    m = re.search(r"\bvertices\s*\((.*?)\n\s*\)\s*;", text, flags=re.S)
    verts = [tuple(float(v) for v in t.split())
             for t in re.findall(r"\(([^()]*)\)", m.group(1))]
    assert len(verts) == 8, verts
    xmax = max(v[0] for v in verts)
    ymin, ymax = min(v[1] for v in verts), max(v[1] for v in verts)
    x_top = xmax + math.tan(math.radians(degrees)) * (ymax - ymin)
    moved = [(x_top if (x == xmax and y == ymax) else x, y, z) for x, y, z in verts]
    assert sum(a != b for a, b in zip(verts, moved)) == 2
    body = "\n".join(f"    ({x:.12g} {y:.12g} {z:.12g})" for x, y, z in moved)
    block_mesh_dict.write_text(text[:m.start(1)] + "\n" + body + text[m.end(1):])
    return x_top


@pytest.fixture(scope="module")
def tilted_case(tmp_path_factory):
    """The tilted tutorial, meshed and initialised (blockMesh, setFields)."""
    case = fu.copy_tutorial(TUTORIAL, tmp_path_factory.mktemp("fb") / "tilted")
    x_top = tilt_right_wall(case / "system" / "blockMeshDict", TILT_DEG)
    # setFields' packed-bed box ends at the old wall (x = 0.15): widen it to the new one.
    sfd = case / "system" / "setFieldsDict"
    text = sfd.read_text()
    assert "(0.15 0.5 0.1)" in text
    sfd.write_text(text.replace("(0.15 0.5 0.1)", f"({x_top + 0.1:.6g} 0.5 0.1)"))
    cd = case / "system" / "controlDict"
    dt = fu.scalar_entry(cd.read_text(), "deltaT")
    fu.edit_dict(cd, endTime=f"{N_STEPS * dt:.12g}", adjustTimeStep="no",
                 writeControl="timeStep", writeInterval=str(N_STEPS // 4),
                 writeFormat="ascii", writeCompression="off")
    for f in ("alpha.air", "alpha.particles"):
        shutil.copyfile(case / "0" / f"{f}.orig", case / "0" / f)
    fu.run_foam(["blockMesh"], case)
    fu.run_foam(["setFields"], case)
    return case


def run_solver(tilted_case, tmp_path, exe):
    case = tmp_path / "case"
    shutil.copytree(tilted_case, case)
    run = fu.run_foam([exe], case, timeout=SOLVER_TIMEOUT, log_name="twoPhaseEulerFoam",
                      check=False)
    print(f"{exe}: exit {run.returncode}, {len(fu.time_steps(run.log))} steps,"
          f" {run.seconds:.1f} s")
    return case, run


def alpha_max(case):
    return fu.scalar_entry(fu.sub_dict((case / "constant" / "phaseProperties").read_text(),
                                       "particles"), "alphaMax")


def last_alpha(case):
    last = fu.time_dirs(case)[-1]
    return last, fu.read_scalar_field(last / "alpha.particles")


def test_project_solver_runs_tilted_bed(tilted_case, tmp_path):
    case, run = run_solver(tilted_case, tmp_path, fu.BUILD_BIN / "twoPhaseEulerFoam")
    assert run.returncode == 0, f"exit {run.returncode}:\n{fu.tail(run.log)}"
    steps = fu.time_steps(run.log)
    assert len(steps) == N_STEPS, f"{len(steps)} time steps, expected {N_STEPS}"
    assert re.search(r"^End[ \t]*$", run.log, flags=re.M)
    amax = alpha_max(case)
    assert amax == pytest.approx(0.62)
    last, alpha = last_alpha(case)
    end_time = fu.scalar_entry((case / "system" / "controlDict").read_text(), "endTime")
    assert float(last.name) == pytest.approx(end_time), f"last written time {last.name}"
    assert all(math.isfinite(a) for a in alpha)
    lo, hi = min(alpha), max(alpha)
    print(f"alpha.particles at t = {last.name}: [{lo:g}, {hi:g}], alphaMax {amax}")
    assert lo >= -ALPHA_TOL and hi <= amax + ALPHA_TOL, (lo, hi, amax)


def test_packaged_solver_fails_tilted_bed(tilted_case, tmp_path):
    """Proof that the project's build matters: Debian's binary fails on this mesh."""
    exe = fu.PACKAGED_BIN / "twoPhaseEulerFoam"
    if not exe.exists():
        pytest.skip(f"packaged {exe} not installed (apt-get install openfoam)")
    case, run = run_solver(tilted_case, tmp_path, exe)
    assert not run.timed_out, f"packaged solver still running after {SOLVER_TIMEOUT} s"
    reasons = []
    if run.returncode != 0:
        reasons.append(f"exit {run.returncode}")
    if "Floating point exception" in run.log:
        reasons.append("floating point exception")
    if re.search(r"\bnan\b", run.log, flags=re.I):
        reasons.append("NaN in the log")
    if len(fu.time_steps(run.log)) < N_STEPS:
        reasons.append(f"stopped after {len(fu.time_steps(run.log))} steps")
    last, alpha = last_alpha(case)
    if float(last.name) > 0:
        amax = alpha_max(case)
        if not all(-ALPHA_TOL <= a <= amax + ALPHA_TOL for a in alpha):
            reasons.append(f"alpha.particles out of [0, {amax}] at t = {last.name}")
    print("packaged solver failed:", "; ".join(reasons))
    assert reasons, ("the packaged twoPhaseEulerFoam ran the tilted bed correctly: the "
                     "defect of notes/openfoam.md 'Critical' no longer reproduces")
