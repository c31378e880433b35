"""The DEM cross-check of a part's programs: the same cavity, powder and program in
LIGGGHTS, at a reduced particle count, into results/part-<name>/dem/<level>/<program>/
with run.json (the reductions, as every DEM run records them) and timeseries.csv (the
share of the fill left: particles in the simulation box over those at the start).

The reduced version of the part: the cavity as drawn, the particles enlarged until the
thinnest channel spans DIAMETERS_ACROSS of them (and at most MAX_PARTICLES fill it). The
powder's contact rules are the scenes' (dem/physics.py: the overlap-softened modulus, a
time step of 0.2 Rayleigh times dividing the vibration period, tan(phi) sliding and 0.05
rolling friction, the restitution unchanged). The fill is a face-centred cubic lattice at
the as-printed solids fraction inside the cavity, settled for SETTLE_S with the outlet
closed. Each step of the program then sets
gravity (precessed by the scenes' Eq 34-38 lines) and moves the step's walls rigidly
along gravity by the step's sinusoid (fix move/mesh wiggle): in the DEM the part shakes,
where the continuum only heats the powder at those walls (Eq 28-30). A particle that
leaves the box around the part (its bounds grown by the largest amplitude and a diameter)
is deleted, so the outlet must lie on those bounds.
"""
from __future__ import annotations

import hashlib
import json
import math
import re
import shutil
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd

from ..dem import deck as scene_deck
from ..dem import physics
from ..dem.runner import liggghts_version, liggghts_command, code_hash as dem_code_hash
from ..paths import RESULTS
from ..runs import archive, supervise
from ..runs.record import RunRecord, write_timeseries
from ..scenes.selection import select_models
from .check import parse_outlet
from .levels import PART_LEVELS_M, cell_size_m
from .powders import powder_scene
from .program import Program, check_walls
from .run import EMPTY_FRACTION, PartRun, program_slug
from .surface import PartRefusal, PartSurface, check_thickness, contains_points, load_part
from .voxels import write_ascii_stl

#: the thinnest channel spans this many DEM diameters (the reduction's floor: a square
#: opening of 8 d still passes a non-cohesive flow, Beverloo's k ~ 1.5 d per side)
DIAMETERS_ACROSS = 8
#: the fill has at most this many particles (the diameter grows until it does)
MAX_PARTICLES = 20000
#: settling time with the outlet closed, before the program starts
SETTLE_S = 0.05
#: the share of the fill left is printed this often
OUTPUT_S = 0.005
G_M_S2 = 9.81


@dataclass
class PartDemPlan:
    diameter_m: float
    real_diameter_m: float
    density_kg_m3: float
    youngs_Pa: float
    poisson: float
    restitution: float
    wall_restitution: float
    friction: float
    wall_friction: float
    rolling_friction: float
    dt_s: float
    rayleigh_s: float
    time_step_rule: str
    speed_scale_m_s: float
    particles: int
    real_particles: float
    fill_solids_fraction: float
    box_m: list
    settle_steps: int
    output_steps: int
    step_steps: list
    reductions: list

    @property
    def particle_mass_kg(self) -> float:
        return self.density_kg_m3 * math.pi / 6 * self.diameter_m ** 3


def _g(x: float) -> str:
    return f"{x:.10g}"


def fcc_cell_m(d: float, solids_fraction: float) -> float:
    """The cube edge of a face-centred cubic lattice of spheres of diameter d (4 per cube)
    at the solids fraction: a = (4 (pi/6) d^3 / fraction)^(1/3); its neighbours are a/sqrt(2)
    apart, more than d below the close-packed 0.74, so no two spheres overlap."""
    return (4 * math.pi / 6 * d ** 3 / solids_fraction) ** (1 / 3)


def lattice_fill(part: PartSurface, d: float, solids_fraction: float) -> np.ndarray:
    """Centres of the FCC lattice at the solids fraction whose spheres lie inside the
    cavity: the centre and the six points a radius away along the axes inside."""
    a = fcc_cell_m(d, solids_fraction)
    lo, hi = part.bounds_m()
    axes = [np.arange(x0 + 0.5 * d, x1, a) for x0, x1 in zip(lo, hi)]
    cube = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    grid = np.concatenate([cube + np.asarray(o) * a for o in
                           ((0, 0, 0), (0, 0.5, 0.5), (0.5, 0, 0.5), (0.5, 0.5, 0))])
    keep = contains_points(part, grid)
    for k in range(3):
        for sign in (-1.0, 1.0):
            shift = np.zeros(3)
            shift[k] = sign * 0.5 * d
            keep[keep] &= contains_points(part, grid[keep] + shift)
    return grid[keep]


def _check_outlet_on_bounds(part: PartSurface) -> None:
    lo, hi = part.bounds_m()
    tol = 1e-6 * part.size_m()
    pts = part.solids[part.outlet].reshape(-1, 3)
    for k in range(3):
        for bound in (lo[k], hi[k]):
            if np.all(np.abs(pts[:, k] - bound) < tol):
                return
    raise PartRefusal(f"--outlet = {part.outlet!r}: the DEM cross-check needs the outlet on the "
                      "part's bounding box (a particle counts as drained when it leaves the box "
                      f"around the part); this outlet spans {pts.min(axis=0)} to {pts.max(axis=0)} m")


def plan_part_dem(part: PartSurface, thinnest_m: float, scene, program: Program) -> tuple[PartDemPlan, np.ndarray]:
    """The reduced DEM of the part under the program, and its fill's particle centres."""
    pw = scene.powder
    cohesive = [c for c in select_models(scene).choices if c.name == "cohesion" and c.engine == "dem"]
    if cohesive and cohesive[0].active:
        raise PartRefusal(f"--powder = {pw.name!r}: cohesive ({cohesive[0].reason}); the part's DEM "
                          "cross-check runs non-cohesive powders only (in625)")
    _check_outlet_on_bounds(part)
    volume = part.volume_m3()
    packing = scene.fill.solids_fraction
    d_fit = (packing * volume / MAX_PARTICLES / (math.pi / 6)) ** (1 / 3)
    d = max(pw.mean_diameter_m, thinnest_m / DIAMETERS_ACROSS, d_fit)
    centres = lattice_fill(part, d, packing)
    while len(centres) > MAX_PARTICLES:
        d *= 1.05
        centres = lattice_fill(part, d, packing)
    if len(centres) == 0:
        raise PartRefusal(f"the cavity holds no sphere of {1e3 * d:.3g} mm on a lattice")
    vibrations = [s.vibration for s in program.step if s.vibration]
    v_c = max([math.sqrt(G_M_S2 * thinnest_m)]
              + [v.amplitude_m * 2 * math.pi * v.frequency_Hz for v in vibrations])
    poisson = pw.poisson_ratio
    youngs = physics.softened_youngs_modulus(pw.youngs_modulus_Pa, d, pw.solid_density_kg_m3,
                                             poisson, v_c, physics.DemOptions().overlap_fraction)
    t_r = physics.rayleigh_time_s(d / 2, pw.solid_density_kg_m3, youngs, poisson)
    fastest = max((v.frequency_Hz for v in vibrations), default=None)
    ts = physics.choose_time_step(t_r, physics.DemOptions(), 1.0 / fastest if fastest else None)
    per_output = max(1, round(OUTPUT_S / ts.dt_s))
    step_steps = [max(1, round(s.duration_s / ts.dt_s)) for s in program.step]
    pad = max([v.amplitude_m for v in vibrations], default=0.0) + d
    lo, hi = part.bounds_m()
    real = volume * scene.fill.solids_fraction / (math.pi / 6 * pw.mean_diameter_m ** 3)
    fill_fraction = len(centres) * math.pi / 6 * d ** 3 / volume
    reductions = [
        f"particles enlarged from {1e6 * pw.mean_diameter_m:.3g} um to {1e6 * d:.4g} um (the thinnest "
        f"channel, {1e3 * thinnest_m:.3g} mm, spans {thinnest_m / d:.3g} of them; at most "
        f"{MAX_PARTICLES} particles): {len(centres)} simulated against {real:.3g} in the part",
        f"a face-centred cubic fill at the as-printed {packing:g} in the bulk, "
        f"{fill_fraction:.3f} of the cavity with the layer at the walls (the continuum: {packing:g} "
        f"throughout), settled {SETTLE_S:g} s with the outlet closed",
        "the vibrated walls move rigidly along gravity (the continuum's walls stand still and "
        "heat the powder, Eq 28-30)",
        "dry: the air is not modelled",
    ]
    plan = PartDemPlan(
        diameter_m=d, real_diameter_m=pw.mean_diameter_m, density_kg_m3=pw.solid_density_kg_m3,
        youngs_Pa=youngs, poisson=poisson, restitution=pw.restitution,
        wall_restitution=pw.wall_restitution if pw.wall_restitution is not None else pw.restitution,
        friction=physics.sliding_friction(pw.friction_angle_deg),
        wall_friction=physics.sliding_friction(pw.wall_friction_angle_deg or pw.friction_angle_deg),
        rolling_friction=physics.DemOptions().rolling_friction, dt_s=ts.dt_s, rayleigh_s=t_r,
        time_step_rule=ts.rule, speed_scale_m_s=v_c, particles=len(centres), real_particles=real,
        fill_solids_fraction=fill_fraction,
        box_m=[(lo - pad).tolist(), (hi + pad).tolist()],
        settle_steps=max(1, round(SETTLE_S / ts.dt_s)), output_steps=per_output,
        step_steps=step_steps, reductions=reductions)
    return plan, centres


def write_data(path: Path, plan: PartDemPlan, centres: np.ndarray) -> None:
    """A LIGGGHTS data file: the box and the particles (id type diameter density x y z)."""
    lo, hi = plan.box_m
    lines = ["powderbench part DEM fill", "", f"{len(centres)} atoms", "2 atom types", ""]
    lines += [f"{_g(lo[k])} {_g(hi[k])} {a}lo {a}hi" for k, a in enumerate("xyz")]
    lines += ["", "Atoms", ""]
    lines += [f"{i + 1} 1 {_g(plan.diameter_m)} {_g(plan.density_kg_m3)} {_g(x)} {_g(y)} {_g(z)}"
              for i, (x, y, z) in enumerate(centres)]
    path.write_text("\n".join(lines) + "\n")


def _step_gravity(step, step0: int, origin_m) -> list[str]:
    """Gravity of one step: the scenes' precession lines (dem/deck.py, Eq 34-38) about the
    step's direction where it precesses, a fixed vector otherwise."""
    d = step.gravity_direction
    if not step.precession:
        return [f"fix grav all gravity {_g(G_M_S2)} vector {_g(d[0])} {_g(d[1])} {_g(d[2])}"]
    manipulation = SimpleNamespace(axis=[-c for c in d], origin_m=list(origin_m),
                                   precession_half_angle_deg=step.precession.half_angle_deg,
                                   precession_rate_rad_s=step.precession.rate_rad_s)
    stand_in = SimpleNamespace(gravity_magnitude=G_M_S2, gravity_m_s2=[G_M_S2 * c for c in d],
                               scene=SimpleNamespace(operations=SimpleNamespace(manipulation=manipulation)))
    return [line.replace("${step0}", str(step0)) for line in scene_deck._gravity(stand_in, fill=False)]


def part_deck(plan: PartDemPlan, program: Program, walls: list[str], origin_m) -> str:
    """in.part: read the fill, settle with the outlet capped, then each program step."""
    pair = lambda pp, pw: f"2 {_g(pp)} {_g(pw)} {_g(pw)} {_g(pw)}"   # noqa: E731
    model = "model hertz tangential history rolling_friction epsd2"
    mesh_fixes = [f"fix wall_{w} all mesh/surface file meshes/{w}.stl type 2" for w in walls]
    meshes = " ".join(f"wall_{w}" for w in walls)
    lines = [
        "# powderbench part DEM (powderbench/part/dem.py); generated, do not edit",
        "atom_style granular", "atom_modify map array", "boundary f f f", "newton off",
        "communicate single vel yes", "units si", "read_data particles.data",
        f"neighbor {_g(0.25 * plan.diameter_m)} bin", "neigh_modify delay 0",
        f"fix m1 all property/global youngsModulus peratomtype {_g(plan.youngs_Pa)} {_g(plan.youngs_Pa)}",
        f"fix m2 all property/global poissonsRatio peratomtype {_g(plan.poisson)} {_g(plan.poisson)}",
        "fix m3 all property/global coefficientRestitution peratomtypepair "
        + pair(plan.restitution, plan.wall_restitution),
        "fix m4 all property/global coefficientFriction peratomtypepair "
        + pair(plan.friction, plan.wall_friction),
        "fix m5 all property/global coefficientRollingFriction peratomtypepair "
        + pair(plan.rolling_friction, plan.rolling_friction),
        f"pair_style gran {model}", "pair_coeff * *", f"timestep {_g(plan.dt_s)}",
        *mesh_fixes, "fix cap all mesh/surface file meshes/outlet.stl type 2",
        f"fix wall all wall/gran {model} mesh n_meshes {len(walls) + 1} meshes {meshes} cap",
        "fix integr all nve/sphere",
        "thermo_style custom step atoms ke cpu", f"thermo {plan.output_steps * 20}",
        "thermo_modify lost ignore norm no",
        *_step_gravity(program.step[0].model_copy(update={"precession": None}), 0, origin_m),
        f"run {plan.settle_steps}",
        "unfix grav", "unfix wall", "unfix cap",
        f"fix wall all wall/gran {model} mesh n_meshes {len(walls)} meshes {meshes}",
        f"variable t equal (step-{plan.settle_steps})*dt", "variable n equal atoms",
        f"fix left all print {plan.output_steps} \"${{t}} ${{n}}\" file left.txt screen no "
        "title \"t_s particles\"",
    ]
    step0 = plan.settle_steps
    for i, (step, n) in enumerate(zip(program.step, plan.step_steps)):
        lines.append(f'print "PB_STEP {i} start={step0}"')
        lines += _step_gravity(step, step0, origin_m)
        moved = [w for w in (step.vibration.walls if step.vibration else ()) if w in walls]
        for w in moved:
            a = [step.vibration.amplitude_m * c for c in step.gravity_direction]
            lines.append(f"fix shake_{w} all move/mesh mesh wall_{w} wiggle amplitude "
                         f"{_g(a[0])} {_g(a[1])} {_g(a[2])} period {_g(1 / step.vibration.frequency_Hz)}")
        lines.append(f"run {n}")
        lines += [f"unfix shake_{w}" for w in moved]
        lines.append("unfix grav")
        if step.precession and step.precession.rate_rad_s > 0:
            lines.append("unfix centrifugal")
        step0 += n
    lines += ['print "PB_DONE step=$(step) atoms=$(atoms)"',
              "write_dump all custom final.dump id x y z radius"]
    return "\n".join(lines) + "\n"


def dem_dir(part: str, level: str, program: Program, root: Path = RESULTS) -> Path:
    return root / f"part-{part}" / "dem" / level / program_slug(program)


def _key(plan: PartDemPlan, program: Program, stl: Path, units: str, outlet: str) -> str:
    payload = json.dumps({"plan": asdict(plan), "program": program.model_dump(),
                          "stl": hashlib.sha256(Path(stl).read_bytes()).hexdigest(),
                          "units": units, "outlet": outlet,
                          "code": hashlib.sha256(Path(__file__).read_bytes()).hexdigest()},
                         sort_keys=True, default=str)
    return hashlib.sha256(payload.encode()).hexdigest()[:16]


#: a DEM run measured as a continuum one: its series has t_s and mass_left_fraction_1 (the
#: particles left over those settled), so the share left and the time to 1% read alike
PartDemRun = PartRun


def _prepared(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
              root: Path):
    """Refusals, the reduced part's plan and fill, and the run's folder and inputs hash."""
    scene = powder_scene(powder)
    part = load_part(stl, units, parse_outlet(outlet))
    thinnest = check_thickness(part, level, cell_size_m(level), PART_LEVELS_M)
    walls = [w for w in part.solids if w != part.outlet]
    check_walls(program, list(part.solids), part.outlet)
    plan, centres = plan_part_dem(part, thinnest, scene, program)
    return scene, part, walls, plan, centres, dem_dir(part.name, level, program, root), \
        _key(plan, program, stl, units, outlet)


def _current(rec: RunRecord | None, key: str) -> bool:
    return bool(rec and rec.complete and rec.scene_hash == key and rec.code_hash == dem_code_hash())


def _read(directory: Path) -> RunRecord | None:
    try:
        return RunRecord.read(directory)
    except (FileNotFoundError, ValueError, TypeError):
        return None


def run_part_dem(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
                 root: Path = RESULTS, force: bool = False) -> PartDemRun:
    """The DEM of the program on the reduced part: refusals first, reused when done (from
    results/ or the benchmark archive); an interrupted run is recorded so and starts again
    from its fill (it costs minutes)."""
    scene, part, walls, plan, centres, out, key = _prepared(stl, units, outlet, powder, program,
                                                             level, root)
    out.mkdir(parents=True, exist_ok=True)
    with supervise.run_lock(out):
        previous = _read(out)
        if not force and _current(previous, key):
            return PartDemRun(previous, out, pd.read_csv(out / "timeseries.csv"))
        archived = None if force else archive.reuse(out, lambda rec: _current(rec, key))
        if archived is not None:
            return PartDemRun(archived, out, pd.read_csv(out / "timeseries.csv"))
        return _run(out, plan, centres, part, walls, program, scene, level, key)


def stored_dem(stl: Path, units: str, outlet: str, powder: str, program: Program, level: str,
               root: Path = RESULTS) -> PartDemRun | None:
    """The program's DEM run as stored, running none: current in results/, else in the
    archive; else whatever exists, `stale` saying why it is not current; None if never run."""
    *_, out, key = _prepared(stl, units, outlet, powder, program, level, root)
    base = archive.for_results(root)
    found = [(d, _read(d)) for d in [out] + ([base / out.relative_to(root)] if base else [])]
    for d, rec in found:
        if _current(rec, key):
            return PartDemRun(rec, d, pd.read_csv(d / "timeseries.csv"))
    for d, rec in found:
        if rec is not None and (d / "timeseries.csv").exists():
            why = ("" if not rec.complete else "made by other DEM code" if rec.code_hash != dem_code_hash()
                   else "made from another plan (part, powder, program or deck code)")
            return PartDemRun(rec, d, pd.read_csv(d / "timeseries.csv"), why)
    return None


def _run(out: Path, plan, centres, part, walls, program, scene, level, key) -> PartDemRun:
    for p in ("meshes", "left.txt", "final.dump", "log.part.txt", "screen.part.txt"):
        path = out / p
        shutil.rmtree(path) if path.is_dir() else path.unlink(missing_ok=True)
    (out / "meshes").mkdir()
    for w in [*walls, part.outlet]:
        write_ascii_stl(out / "meshes" / f"{'outlet' if w == part.outlet else w}.stl",
                        {w: part.solids[w]})
    write_data(out / "particles.data", plan, centres)
    lo, hi = part.bounds_m()
    (out / "in.part").write_text(part_deck(plan, program, walls, ((lo + hi) / 2).tolist()))
    record = RunRecord(scene=f"part-{part.name}", scene_hash=key, engine="dem",
                       engine_version=liggghts_version() or "LIGGGHTS", level=level,
                       code_hash=dem_code_hash(), variant=out.name, particles=plan.particles,
                       time_step_s=plan.dt_s, target_simulated_s=program.duration_s,
                       warnings=list(plan.reductions),
                       extra={"program": program.model_dump(), "powder": scene.powder.name,
                              "plan": asdict(plan), "reductions": plan.reductions})
    record.status = "running"
    record.write(out)
    total = plan.settle_steps + sum(plan.step_steps)
    progress = supervise.Progress(f"part DEM {part.name}/{out.name}")
    start = time.monotonic()

    def tick():
        series = _read_left(out / "left.txt", plan)
        t = float(series.t_s.iloc[-1]) if len(series) else -SETTLE_S
        progress.show(f"t = {t:.3g} / {program.duration_s:g} s, "
                      f"{100 * series.mass_left_fraction_1.iloc[-1] if len(series) else 100:.3g}% left, "
                      f"ETA {supervise.eta_text(t + SETTLE_S, program.duration_s + SETTLE_S, time.monotonic() - start)}")
        return None      # the watchdog watches the screen's thermo lines

    cmd = liggghts_command(1) + ["-in", "in.part", "-log", "log.part.txt"]
    try:
        with supervise.sigterm_interrupts():
            outcome = supervise.run(cmd, out, out / "screen.part.txt", on_tick=tick)
    except KeyboardInterrupt:
        record.status, record.message = "interrupted", "stopped before the program's end; reruns from its fill"
        record.write(out)
        raise
    finally:
        progress.close()
    text = (out / "screen.part.txt").read_text(errors="replace")
    series = _with_end(_read_left(out / "left.txt", plan), text, plan)
    record.cpu_s, record.wall_s = outcome.cpu_s, time.monotonic() - start
    record.peak_memory_MiB = outcome.peak_memory_MiB
    record.steps = total
    record.simulated_s = float(series.t_s.iloc[-1]) if len(series) else 0.0
    if outcome.returncode == 0 and "PB_DONE" in text:
        record.status, record.message = "complete", "the program ran to its end"
    else:
        errors = [line for line in text.splitlines() if line.startswith("ERROR")]
        record.status = "failed"
        record.message = "; ".join(errors) or f"LIGGGHTS ended with exit code {outcome.returncode}"
    if len(series):
        write_timeseries(out, series)
        empty = series[series.mass_left_fraction_1 <= EMPTY_FRACTION]
        record.extra["time_to_empty_s"] = float(empty.t_s.iloc[0]) if len(empty) else None
    record.write(out)
    return PartDemRun(record, out, series)


def _with_end(series: pd.DataFrame, screen: str, plan: PartDemPlan) -> pd.DataFrame:
    """The count at the program's last step (PB_DONE), where the outputs end before it."""
    done = re.search(r"^PB_DONE step=(\d+) atoms=(\d+)", screen, re.M)
    if not done:
        return series
    t = (int(done.group(1)) - plan.settle_steps) * plan.dt_s
    if len(series) and t <= series.t_s.iloc[-1] + 1e-12:
        return series
    n = int(done.group(2))
    end = pd.DataFrame({"t_s": [t], "particles_in_box_1": [n], "mass_in_domain_kg": [n * plan.particle_mass_kg],
                        "mass_left_fraction_1": [n / plan.particles]})
    return pd.concat([series, end], ignore_index=True)


def _read_left(path: Path, plan: PartDemPlan) -> pd.DataFrame:
    """left.txt (fix print: t_s particles) as the share of the settled fill left."""
    try:
        rows = [line.split() for line in path.read_text().splitlines()
                if line and not line.startswith("#") and not line.startswith("t_s")]
    except FileNotFoundError:
        rows = []
    frame = pd.DataFrame([(float(a), int(float(b))) for a, b in rows],
                         columns=["t_s", "particles_in_box_1"])
    frame["mass_in_domain_kg"] = frame.particles_in_box_1 * plan.particle_mass_kg
    frame["mass_left_fraction_1"] = frame.particles_in_box_1 / plan.particles
    return frame


def checked_programs(ranked: list) -> list[tuple[str, object]]:
    """Which of the ranked continuum runs the DEM checks: the best and the worst, and the
    best-ranked program without vibration where it is neither (the continuum cannot rank
    unvibrated programs: report.LIMITS)."""
    picks = [("best", ranked[0]), ("worst", ranked[-1])]
    still = [r for r in ranked if not any(s.get("vibration") for s in r.record.extra["program"]["step"])]
    if still and still[0] is not ranked[0] and still[0] is not ranked[-1]:
        picks.append(("best without vibration", still[0]))
    return picks


def cross_check(stl: Path, units: str, outlet: str, powder: str, level: str, ranked: list,
                root: Path = RESULTS, run: bool = True) -> list[tuple[str, object, PartDemRun | None]]:
    """(role, continuum run, DEM run) of each checked program; with run=False the DEM runs
    as they are stored (stored_dem; None where there is none)."""
    from .program import parse_program
    out = []
    for role, cont in checked_programs(ranked):
        program = parse_program(cont.record.extra["program"], "search")
        if run:
            print(f"[part DEM cross-check] {role}: {program.name}", flush=True)
            dem = run_part_dem(stl, units, outlet, powder, program, level, root)
        else:
            dem = stored_dem(stl, units, outlet, powder, program, level, root)
        out.append((role, cont, dem))
    return out
