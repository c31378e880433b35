"""LIGGGHTS input decks of a DEM run: in.fill (fill and settle) and in.main (the discharge
or vibration phase, always started from a restart file).

Because in.main always reads a restart file, resuming an interrupted run and starting
the main phase after the fill are the same code path. Python passes the resume point
with `-var` (restartfile, step0, nout0, seg); the decks declare these as index
variables (a `-var` makes an index variable; redefining it as equal-style would fail).

Machine-readable lines the runner reads from the screen: PB_FILL, PB_SETTLE,
PB_SETTLED, PB_TIMESTEP, PB_CHUNK, PB_DONE.
"""
from __future__ import annotations

import math

from .layout import Layout
from .physics import TEMPLATE_SEEDS
from .plan import DemPlan

#: granular contact model (Hertz, tangential history, EPSD2 rolling friction)
def contact_model(plan: DemPlan) -> str:
    cohesion = " cohesion sjkr" if plan.cohesion_J_m3 is not None else ""
    return f"model hertz tangential history{cohesion} rolling_friction epsd2"


def _g(x: float) -> str:
    return f"{x:.10g}"


#: atom types: 1 particles, 2 walls, 3 the temporary plug and lid (as walls, but never
#: cohesive, so that no powder sticks to them when they are removed)
N_TYPES = 3
#: a VTK frame of the particles every this many outputs (10 frames over a run)
OUTPUTS_PER_VTK_FRAME = 10


def _pair_matrix(pp: float, pw: float, pt: float | None = None) -> str:
    pt = pw if pt is None else pt
    m = [[pp, pw, pt], [pw, pw, pt], [pt, pt, pt]]
    return f"{N_TYPES} " + " ".join(_g(v) for row in m for v in row)


def fill_round_steps(plan: DemPlan, layout: Layout) -> int:
    """Steps between insertion rounds: the time to fall through the insertion region,
    as a whole number of output intervals."""
    g = plan.gravity_magnitude
    height = max(layout.insert_volume_m3, 1e-30) ** (1 / 3)
    t_fall = max(0.02, math.sqrt(2 * height / g))
    return plan.output_steps * max(1, math.ceil(t_fall / plan.dt_s / plan.output_steps))


def settle_chunk_steps(plan: DemPlan) -> int:
    """Steps between settling checks: about 0.01 s, a whole number of output intervals."""
    return plan.output_steps * max(1, math.ceil(0.01 / plan.dt_s / plan.output_steps))


def _physics(plan: DemPlan, layout: Layout, meshes: list, fill: bool) -> list[str]:
    d = plan.diameter_m
    out = []
    out.append(f"neighbor {_g(0.25 * d)} bin")
    out.append(f"neigh_modify delay 0 binsize {_g(layout.neighbor_bin_m)}")
    out.append("fix m1 all property/global youngsModulus peratomtype "
               + " ".join([_g(plan.youngs_Pa)] * N_TYPES))
    out.append("fix m2 all property/global poissonsRatio peratomtype "
               + " ".join([_g(plan.poisson)] * N_TYPES))
    out.append("fix m3 all property/global coefficientRestitution peratomtypepair "
               + _pair_matrix(plan.restitution, plan.wall_restitution))
    out.append("fix m4 all property/global coefficientFriction peratomtypepair "
               + _pair_matrix(plan.friction, plan.wall_friction))
    out.append("fix m5 all property/global coefficientRollingFriction peratomtypepair "
               + _pair_matrix(plan.rolling_friction, plan.rolling_friction))
    if plan.cohesion_J_m3 is not None:
        out.append("fix m6 all property/global cohesionEnergyDensity peratomtypepair "
                   + _pair_matrix(plan.cohesion_J_m3, plan.cohesion_J_m3, 0.0))
    out.append(f"pair_style gran {contact_model(plan)}")
    out.append("pair_coeff * *")
    out.append(f"timestep {_g(plan.dt_s)}")
    out.extend(_gravity(plan, fill))
    for m in meshes:
        planar = "/planar" if m.role == "outlet" else ""
        wall_type = 3 if m.role in ("plug", "lid", "cap") else 2
        out.append(f"fix {m.fix_id} all mesh/surface{planar} file {m.file} type {wall_type}")
    walls = [m for m in meshes if m.role != "outlet"]
    out.append(f"fix wall all wall/gran {contact_model(plan)} mesh n_meshes {len(walls)} "
               f"meshes {' '.join(m.fix_id for m in walls)}")
    return out


def _gravity(plan: DemPlan, fill: bool) -> list[str]:
    """Scene gravity; in the main phase of a manipulated scene, gravity precessing on a
    cone of half-angle theta about the manipulation axis at rate omega (paper Eq 34-37)
    and the centrifugal acceleration w^2 r_perp on the particles (Eq 38)."""
    gm = plan.gravity_magnitude
    gx, gy, gz = (c / gm for c in plan.gravity_m_s2)
    m = plan.scene.operations.manipulation
    if fill or m is None or (m.precession_half_angle_deg == 0 and m.precession_rate_rad_s == 0):
        return [f"fix grav all gravity {_g(gm)} vector {_g(gx)} {_g(gy)} {_g(gz)}"]
    a = [float(c) for c in m.axis]
    n = math.sqrt(sum(c * c for c in a))
    a = [c / n for c in a]
    ref = [0.0, 0.0, 1.0] if abs(a[2]) < 0.9 else [1.0, 0.0, 0.0]
    e1 = [a[1] * ref[2] - a[2] * ref[1], a[2] * ref[0] - a[0] * ref[2], a[0] * ref[1] - a[1] * ref[0]]
    n1 = math.sqrt(sum(c * c for c in e1))
    e1 = [c / n1 for c in e1]
    e2 = [a[1] * e1[2] - a[2] * e1[1], a[2] * e1[0] - a[0] * e1[2], a[0] * e1[1] - a[1] * e1[0]]
    th = math.radians(m.precession_half_angle_deg)
    w = m.precession_rate_rad_s
    ct, st = math.cos(th), math.sin(th)
    lines = [f"variable phase equal {_g(w)}*(step-${{step0}})*dt"]
    for i, axis in enumerate("xyz"):
        lines.append(f"variable g{axis} equal {_g(-ct * a[i])}+{_g(st * e1[i])}*cos(v_phase)"
                     f"+{_g(st * e2[i])}*sin(v_phase)")
    lines.append(f"fix grav all gravity {_g(gm)} vector v_gx v_gy v_gz")
    if w > 0:
        o = [float(c) for c in m.origin_m]
        rel = [f"({c}-{_g(o[i])})" for i, c in enumerate("xyz")]
        dot = "+".join(f"{rel[i]}*{_g(a[i])}" for i in range(3))
        for i, axis in enumerate("xyz"):
            lines.append(f"variable fc{axis} atom mass*{_g(w * w)}*({rel[i]}-({dot})*{_g(a[i])})")
        lines.append("fix centrifugal all addforce v_fcx v_fcy v_fcz")
    return lines


def _header_fresh(plan: DemPlan, layout: Layout) -> list[str]:
    xlo, xhi, ylo, yhi, zlo, zhi = layout.box
    bz = "p" if layout.periodic_z else "f"
    return [
        "atom_style granular",
        "atom_modify map array sort 0 0",
        f"boundary f f {bz}",
        "newton off",
        "communicate single vel yes",
        "units si",
        f"region simbox block {_g(xlo)} {_g(xhi)} {_g(ylo)} {_g(yhi)} {_g(zlo)} {_g(zhi)} units box",
        f"create_box {N_TYPES} simbox",
    ]


def _banner(plan: DemPlan, which: str) -> list[str]:
    return [f"# powderbench DEM, {which}: scene {plan.scene.name}, level {plan.level_name}",
            "# generated by powderbench.dem.deck from the scene file; do not edit"]


def fill_deck(plan: DemPlan, layout: Layout, max_rounds: int = 12) -> str:
    """Fill with repeated insertion rounds until the requested count is in, settle until
    the rms speed falls below settle_speed_fraction x sqrt(g d), then write
    restart/settled.restart and settled.dump."""
    o = plan.options
    meshes = layout.by_role("wall", "vibrating", "plug", "lid", "cap")
    n = plan.requested_particles
    out_steps = plan.output_steps
    rounds = fill_round_steps(plan, layout)
    chunk = settle_chunk_steps(plan)
    settle_rounds = max(1, math.ceil(o.max_settle_s / (chunk * plan.dt_s)))
    ke_threshold = 0.5 * plan.particle_mass_kg * (o.settle_speed_fraction ** 2) * \
        plan.gravity_magnitude * plan.diameter_m
    lines = _banner(plan, "fill and settle") + _header_fresh(plan, layout)
    lines += _physics(plan, layout, meshes, fill=True)
    lines += layout.region_commands
    lines += [
        "fix integr all nve/sphere",
        f"fix pts all particletemplate/sphere {TEMPLATE_SEEDS[0]} atom_type 1 density constant "
        f"{_g(plan.density_kg_m3)} radius constant {_g(plan.radius_m)}",
        f"fix pdd all particledistribution/discrete {TEMPLATE_SEEDS[1]} 1 pts 1.0",
        f"fix tscheck all check/timestep/gran {out_steps} 0.3 0.3 warn no",
        "thermo_style custom step atoms ke cpu f_tscheck[1] f_tscheck[2]",
        f"thermo {out_steps}",
        "thermo_modify lost ignore norm no",
        f"variable N equal {n}",
        "variable na equal atoms",
        f"variable round loop {max_rounds}",
        "label fill",
        "variable nin equal count(all,ins)",
        "variable want equal ${nin}+${N}-${na}",
        f"fix ins all insert/pack seed {o.seed} distributiontemplate pdd maxattempt 300 "
        f"insert_every once overlapcheck {'yes' if o.insertion_overlap_check else 'no'} "
        "all_in no vel constant 0 0 0 region ins "
        "particles_in_region ${want} ntry_mc 20000",
        f"run {rounds}",
        "unfix ins",
        'print "PB_FILL round=${round} inserted=${na} requested=${N}"',
        'if "${na} >= ${N}" then "jump SELF filled"',
        "next round",
        "jump SELF fill",
        "label filled",
        f"variable sround loop {settle_rounds}",
        "label settle",
        f"run {chunk}",
        'print "PB_SETTLE round=${sround} ke_per_particle_J=$(ke/atoms)"',
        f'if "$(ke/atoms) < {_g(ke_threshold)}" then "jump SELF settled"',
        "next sround",
        "jump SELF settle",
        "label settled",
        'print "PB_TIMESTEP rayleigh_fraction=$(f_tscheck[1]) hertz_fraction=$(f_tscheck[2])"',
        "write_dump all custom settled.dump id x y z radius",
        'print "PB_SETTLED step=$(step) atoms=$(atoms) ke_per_particle_J=$(ke/atoms) '
        f'threshold_J={_g(ke_threshold)}"',
        "write_restart restart/settled.restart",
    ]
    return "\n".join(lines) + "\n"


def main_deck(plan: DemPlan, layout: Layout, bed_dumps: bool) -> str:
    """The main phase from a restart file: plug and lid removed, vibration and
    manipulation on, outputs every output_steps, a restart every restart_steps (a whole
    number of vibration periods after step0), stop at step_end or when emptied."""
    meshes = layout.by_role("wall", "vibrating", "cap")
    outlet = layout.by_role("outlet") if layout.has_outlet else []
    lines = _banner(plan, "main phase (from a restart file)") + [
        "variable restartfile index restart/settled.restart",
        "variable step0 index 0",
        "variable step_end index 0",
        "variable nout0 index 0",
        "variable seg index 0",
        "variable nempty index -1",
        "variable stall_chunks index 1000000000",
        "read_restart ${restartfile}",
        "newton off",
        "communicate single vel yes",
    ]
    lines += _physics(plan, layout, meshes + outlet, fill=False)
    lines.append("fix integr all nve/sphere")
    for m in layout.by_role("vibrating"):
        v = next(v for v in plan.vibrations if v.wall == m.wall)
        ax, ay, az = (v.amplitude_m * c for c in v.direction)
        lines.append(f"fix move_{m.name} all move/mesh mesh {m.fix_id} wiggle amplitude "
                     f"{_g(ax)} {_g(ay)} {_g(az)} period {_g(v.period_s)}")
    lines += [c for c in layout.region_commands if c.startswith("region dom")]
    lines += [
        "variable stp equal step",
        "variable t equal (step-${step0})*dt",
        "variable na equal atoms",
        "variable ndom equal " + ("count(all,dom)" if layout.has_outlet else "atoms"),
    ]
    if outlet:
        lines.append(f"fix mf all massflow/mesh mesh {outlet[0].fix_id} vec_side 0 -1 0 count once")
        lines.append("variable nout equal ${nout0}+f_mf[2]")
    else:
        lines.append("variable nout equal ${nout0}")
    if layout.passage_exit_m is not None:
        # particles that have left the orifice / slot / duct: below its lower end, or out
        lines.append(f"region below block INF INF 0 {_g(layout.passage_exit_m)} INF INF units box")
        lines.append("variable npass equal count(all,below)+v_nout")
    else:
        lines.append("variable npass equal 0")
    lines += [
        f"fix tsout all print {plan.output_steps} \"${{stp}} ${{t}} ${{na}} ${{ndom}} ${{nout}} "
        "${npass}\" file ts.${seg}.txt screen no title \"step t_s atoms n_domain n_out n_passed\"",
        "thermo_style custom step atoms ke cpu",
        f"thermo {plan.output_steps}",
        "thermo_modify lost ignore norm no",
    ]
    if bed_dumps:
        lines.append(f"dump bed all custom {plan.output_steps} dumps/bed.${{seg}}.txt id y")
    # particles with their velocities for ParaView, one file per frame named by its step
    lines.append(f"dump flow all custom/vtk {plan.output_steps * OUTPUTS_PER_VTK_FRAME} "
                 "dumps/particles_*.vtk id type x y z vx vy vz radius")
    lines += [
        "variable nstall equal 0",
        "variable pprev equal -1",
        "label chunk",
        # min(a, b) = (a + b - |a - b|) / 2 (LAMMPS's min() is a special function)
        f"variable next equal 0.5*(${{step_end}}+step+{plan.restart_steps}"
        f"-abs(${{step_end}}-step-{plan.restart_steps}))",
        "run ${next} upto",
        'if "$(step) >= ${step_end}" then "jump SELF done"',
        'if "${ndom} <= ${nempty}" then "jump SELF done"',
        # (LIGGGHTS cannot write a restart of an empty box: the checks above come first)
        "write_restart restart/main.$(step).restart",
        'print "PB_CHUNK step=$(step) t=${t} atoms=${na} ndom=${ndom} nout=${nout}"',
        # arrested flow: nothing passed the orifice for stall_chunks chunks in a row
        'if "${npass} == ${pprev}" then "variable nstall equal $(v_nstall+1)" '
        'else "variable nstall equal 0"',
        "variable pprev equal ${npass}",
        'if "${nstall} >= ${stall_chunks}" then "jump SELF arrested"',
        "jump SELF chunk",
        "label arrested",
        'print "PB_ARRESTED step=$(step) t=${t} npass=${npass} chunks=${nstall}"',
        "label done",
        'print "PB_DONE step=$(step) t=${t} atoms=${na} ndom=${ndom} nout=${nout} npass=${npass}"',
    ]
    lines.append('if "${na} > 0" then "write_dump all custom dumps/done.${seg}.txt id x y z"')
    return "\n".join(lines) + "\n"
