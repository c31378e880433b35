"""The two wall conditions of libpowderbenchGranular in real twoPhaseEulerFoam runs on
a closed 10 x 20 box (tests/openfoam/wall_cases.py: 20 mm x 40 mm, settled powder
alpha 0.55 in the lower half, gas above, kineticTheory RAS on the particles as the
fluidisedBed tutorial).

pbJohnsonJacksonParticleSlip (stock v1912 JohnsonJacksonParticleSlip with its
uninitialised partialSlip refValue zeroed, shared notes/openfoam.md "Second defect"):
  - solids mass kept to 1e-6, wall-normal velocity zero, wall speed below free fall;
  - the stock condition on the same case crashes or loses solids (see that test).
pbVibratingWallParticleTheta (stock JohnsonJacksonParticleTheta + vibration flux Q0,
paper Eq 28-30):
  - wall value, coefficients and the flux balance kappa dTheta/dn = K (Tref - Tw) + Q0
    against the Python reference of wall_cases.py (1e-6), both restitution branches;
  - near-wall Theta rises with V_rms (amplitudes 0, 0.5, 1.25 mm at 25 Hz);
  - zero amplitude and zero frequency reproduce the stock condition (1e-12);
  - missing / out-of-range coefficients stop the run with a FatalIOError naming
    keyword, patch and value.
Each solver run takes 0.1 to 3 s (300 steps of 200 cells: about 2 s)."""

from __future__ import annotations

import math

import pytest

import foamutil as fu
import wall_cases as wc
from at_once import in_threads

pytestmark = [pytest.mark.solver]

N_STEPS_SLIP = 300          # "a few hundred steps" (brief); 0.06 s simulated
MASS_TOL = 1e-6             # relative, brief
N_STARTUP = 5               # steps of pressure start-up excluded from the drift check
U_NORMAL_TOL = 1e-12        # m/s: U_w.n is (1-f)*(U_P - n(n.U_P)).n, round-off only
FIELD_TOL = 1e-12           # relative, zero amplitude vs stock (brief)
REF_TOL = 1e-6              # relative, condition vs Python reference (brief)
FREQ = 25.0                 # Hz, brief
AMPLITUDES = (0.0, 0.5e-3, 1.25e-3)   # m, brief (1.25 mm: paper's vibrated bed)
E_FLOOR, E_WALLS, PHI = 0.8, 1.0, 0.25  # walls e_w = 1: the stock special case
SOLVER_TIMEOUT = 120


# --------------------------------------------------------------------- helpers
def theta_bc(kind, e_w, frequency=None, amplitude=None, dissipation=None):
    if kind == "stock":
        return {"type": "JohnsonJacksonParticleTheta",
                "restitutionCoefficient": e_w, "specularityCoefficient": PHI}
    entries = {"type": "pbVibratingWallParticleTheta",
               "restitutionCoefficient": e_w, "specularityCoefficient": PHI}
    if frequency is not None:
        entries["frequency"] = frequency
    if amplitude is not None:
        entries["amplitude"] = amplitude
    if dissipation is not None:
        entries["dissipation"] = dissipation
    return entries


def run_case(root, name, **params):
    p = wc.BoxCase(**params)
    case = wc.write_box_case(root / name, p)
    run = wc.run_solver(case, timeout=SOLVER_TIMEOUT, check=False)
    print(f"{name}: exit {run.returncode}, {len(fu.time_steps(run.log))} steps, "
          f"{run.seconds:.1f} s")
    return case, p, run


def wall_velocities(case_time, p):
    """(U, outward normal) of every face of floor and walls."""
    out = []
    for patch in ("floor", "walls"):
        n = p.nx if patch == "floor" else 2 * p.ny + p.nx
        for k, u in enumerate(wc.patch_entry(case_time / "U.particles", patch, "value",
                                             n, "vector")):
            out.append((u, face_normal(p, patch, k)))
    return out


def face_normal(p, patch, k):
    """Outward normal of face k (floor: x order; walls: left ny, right ny, top nx,
    the blockMesh face order, checked against the owner cells in the tests)."""
    if patch == "floor":
        return (0.0, -1.0, 0.0)
    if k < p.ny:
        return (-1.0, 0.0, 0.0)
    if k < 2 * p.ny:
        return (1.0, 0.0, 0.0)
    return (0.0, 1.0, 0.0)


def expected_owners(p, patch):
    if patch == "floor":
        return list(range(p.nx))
    return ([j * p.nx for j in range(p.ny)] + [j * p.nx + p.nx - 1 for j in range(p.ny)]
            + [(p.ny - 1) * p.nx + i for i in range(p.nx)])


def rel_diff(a, b):
    scale = max(abs(a), abs(b))
    return 0.0 if scale == 0 else abs(a - b) / scale


# ------------------------------------------------------------ slip condition
@pytest.fixture(scope="module")
def slip_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("slip")
    names = (("pb", "pbJohnsonJacksonParticleSlip"), ("noSlip", "noSlip"),
             ("stock", "JohnsonJacksonParticleSlip"))
    done = in_threads([(run_case, (root, name), dict(slip_type=st, n_steps=N_STEPS_SLIP,
                                                     write_interval=N_STEPS_SLIP // 3))
                       for name, st in names])
    return {name: run for (name, _), run in zip(names, done)}


def mass_history(case, p):
    m0 = wc.solids_mass(case / "0", p)
    return m0, [(float(t.name), wc.solids_mass(t, p)) for t in fu.time_dirs(case)[1:]]


def test_pb_slip_keeps_solids_mass(slip_runs):
    case, p, run = slip_runs["pb"]
    assert run.returncode == 0, fu.tail(run.log)
    assert len(fu.time_steps(run.log)) == N_STEPS_SLIP
    frac = wc.solids_fraction_per_step(run.log)          # every step, from the log
    frac_ns = wc.solids_fraction_per_step(slip_runs["noSlip"][2].log)
    assert len(frac) == len(frac_ns) == N_STEPS_SLIP
    m0, hist = mass_history(case, p)                      # written fields
    frac0 = m0 / (wc.RHO_P * p.cell_volume * p.nx * p.ny)
    assert abs(frac0 - 0.5 * wc.ALPHA_BED) < 1e-15
    # the log agrees with the written fields (10 printed digits: 1e-9)
    for t, m in hist:
        step = round(t / p.dt)
        assert abs(m / m0 - frac[step - 1] / frac0) < 1e-9, (t, m / m0, frac[step - 1])
    # Closed box: the walls must not let solids through. In the FIRST time step the
    # compressible-air start-up shifts the solids volume by ~9e-6 (twoPhaseSystem::
    # solve's non-conservative alpha1*div(phi) source): measured 9.33e-6 with noSlip
    # walls, 9.38e-6 here; it is a solver property, not a wall effect. The start-up
    # settles within 2 steps (step 1 -> 2: -8e-7, afterwards |change| < 2e-7).
    # Hence two checks, both 1e-6 relative (brief): the mass after the start-up
    # (N_STARTUP steps) stays constant, and at every step it equals that of the
    # same case with impermeable noSlip walls.
    drift = max(abs(f / frac[N_STARTUP - 1] - 1) for f in frac[N_STARTUP - 1:])
    vs_noslip = max(abs(f / frac0 - g / frac0) for f, g in zip(frac, frac_ns))
    print(f"step 1 shift {frac[0] / frac0 - 1:.3e} (noSlip {frac_ns[0] / frac0 - 1:.3e});"
          f" max drift after step {N_STARTUP} {drift:.3e};"
          f" max difference to noSlip {vs_noslip:.3e}")
    assert drift < MASS_TOL
    assert vs_noslip < MASS_TOL


def test_pb_slip_wall_velocity_bounded(slip_runs):
    case, p, run = slip_runs["pb"]
    assert run.returncode == 0
    t_end = N_STEPS_SLIP * p.dt
    # Bound: the free-fall speed g t_end (0.59 m/s; the brief suggests 1 m/s).
    # Everything starts at rest in a closed box. The particle phase is accelerated
    # by gravity; the air-pressure gradient adds only ~rho_air/rho_p g; drag pulls
    # it towards the air, which moves only as far as the falling solids displace
    # it; granular pressure gradients in a bed settling under its own weight do not
    # exceed that weight. So no particle velocity can exceed g t_end, at a wall
    # least of all (stock's random refValue gave 0.77 m/s and more).
    u_bound = wc.G * t_end
    for patch in ("floor", "walls"):     # face order assumed by face_normal
        assert wc.patch_face_cells(case, patch) == expected_owners(p, patch)
    for t in fu.time_dirs(case)[1:]:
        walls = wall_velocities(t, p)
        u_max = max(math.sqrt(sum(c * c for c in u)) for u, _ in walls)
        un_max = max(abs(sum(a * b for a, b in zip(u, n))) for u, n in walls)
        print(f"t = {t.name}: max |U_w| = {u_max:.4g} m/s, max |U_w.n| = {un_max:.3g}")
        assert u_max < u_bound, (t.name, u_max, u_bound)
        # zero refValue => wall value = (1-f) tangential(U_P): no normal component
        assert un_max < U_NORMAL_TOL, (t.name, un_max)


def test_stock_slip_misbehaves(slip_runs):
    """Stock JohnsonJacksonParticleSlip on the same case. Its refValue is
    uninitialised heap memory, so what it does depends on what that memory held.
    Seen here, reproducibly for a given way of starting it: under pytest a
    floating-point crash in step 2 (every run); started from a script, solids mass
    -19.7 %, -33.8 %, -51.7 % at steps 100, 200, 300 and 0.77 m/s wall speed (every
    run). The assertion is therefore only "misbehaves": it crashes, or it changes
    the solids mass by more than 1e-3, or its walls have a normal velocity."""
    case, p, run = slip_runs["stock"]
    if run.returncode != 0:
        print(f"stock: exit {run.returncode} after "
              f"{len(fu.time_steps(run.log))} steps (crash)")
        return  # a crash is the misbehaviour
    frac = wc.solids_fraction_per_step(run.log)
    loss = max(abs(f / (0.5 * wc.ALPHA_BED) - 1) for f in frac)
    un_max = max(abs(sum(a * b for a, b in zip(u, n)))
                 for t in fu.time_dirs(case)[1:] for u, n in wall_velocities(t, p))
    print(f"stock: max |mass change| {loss:.3g}, max |U_w.n| {un_max:.3g} m/s")
    # 1e-3: 1000 times the pb tolerance; 1e-6 m/s: 1e6 times pb's round-off
    assert loss > 1e-3 or un_max > 1e-6, (loss, un_max)


# --------------------------------------------------- vibrating-wall condition
@pytest.mark.parametrize("dissipation", ["consistent", "stock"])
def test_vibrating_wall_matches_python_reference(tmp_path, dissipation):
    """Five steps, every step written at full precision with gs0 and kappa. For
    step n the condition was evaluated (kineticTheoryModel::correct, once per step,
    final outer iteration) with the near-wall Theta of step n-1, the alpha, U,
    gs0, kappa written at step n; the mixed evaluation then used the new Theta_P."""
    n_steps = 5
    case, p, run = run_case(
        tmp_path, "ref", n_steps=n_steps, write_interval=1, write_precision=17,
        write_kinetic_fields=True,
        theta_floor=theta_bc("pb", E_FLOOR, FREQ, 1.25e-3, dissipation),
        theta_walls=theta_bc("pb", E_WALLS, FREQ, 1.25e-3, dissipation))
    assert run.returncode == 0, fu.tail(run.log)
    ncell = p.nx * p.ny
    times = fu.time_dirs(case)
    assert len(times) == n_steps + 1
    owners = {patch: wc.patch_face_cells(case, patch) for patch in ("floor", "walls")}
    for patch in owners:
        assert owners[patch] == expected_owners(p, patch), patch
    delta = {"floor": 2.0 / p.dy, "x": 2.0 / p.dx}   # 1/|Cf - C|, uniform mesh
    n_checked, vib_share = 0, 0.0
    for old, new in zip(times[:-1], times[1:]):
        theta_old = wc.internal_field(old / "Theta.particles", ncell)
        theta_w_old = {patch: wc.patch_entry(old / "Theta.particles", patch, "value",
                                              len(owners[patch]))
                       for patch in owners}
        theta_new = wc.internal_field(new / "Theta.particles", ncell)
        alpha = wc.internal_field(new / "alpha.particles", ncell)
        for patch, e_w in (("floor", E_FLOOR), ("walls", E_WALLS)):
            n = len(owners[patch])
            get = lambda f, key="value", kind="scalar": wc.patch_entry(  # noqa: E731
                new / f, patch, key, n, kind)
            gs0, kappa = get("gs0.particles"), get("kappa.particles")
            u_w = get("U.particles", kind="vector")
            theta_w = get("Theta.particles")
            ref_value, ref_grad = get("Theta.particles", "refValue"), \
                get("Theta.particles", "refGradient")
            fraction = get("Theta.particles", "valueFraction")
            for k, cell in enumerate(owners[patch]):
                a = alpha[cell]  # alpha's walls are zeroGradient
                # independent g0: SinclairJackson from alpha (1e-6, brief)
                assert rel_diff(gs0[k], wc.g0_sinclair_jackson(a)) < REF_TOL
                # independent kappa: Gidaspow from alpha, g0 and the wall Theta
                # that kineticTheoryModel::correct saw (written at step n-1)
                kappa_ref = wc.kappa_gidaspow(a, theta_w_old[patch][k],
                                              wc.g0_sinclair_jackson(a))
                assert rel_diff(kappa[k], kappa_ref) < REF_TOL, (kappa[k], kappa_ref)
                d = delta["floor"] if face_normal(p, patch, k)[0] == 0 else delta["x"]
                rv, rg, f = wc.vibrating_wall_coefficients(
                    alpha=a, g0=wc.g0_sinclair_jackson(a), kappa=kappa_ref,
                    u_wall=u_w[k], theta_p=theta_old[cell], rho=wc.RHO_P, e_w=e_w,
                    phi=PHI, frequency=FREQ, amplitude=1.25e-3, delta=d,
                    dissipation=dissipation)
                tw = wc.mixed_wall_value(rv, rg, f, theta_new[cell], d)
                where = (new.name, patch, k)
                # coefficients and wall value (1e-6 relative, brief)
                for got, want in ((ref_value[k], rv), (ref_grad[k], rg),
                                  (fraction[k], f), (theta_w[k], tw)):
                    assert rel_diff(got, want) < REF_TOL, (where, got, want)
                # the flux balance itself: kappa dT/dn = K (Tref - Tw) + Q0
                q0 = wc.q0_vibration(wc.RHO_P, a, wc.g0_sinclair_jackson(a),
                                     theta_old[cell], wc.v_rms(FREQ, 1.25e-3))
                lhs = kappa[k] * (theta_w[k] - theta_new[cell]) * d
                if e_w != 1.0:
                    jj = kappa[k] * (f * d / (1 - f)) * (rv - theta_w[k])  # K = kappa c
                else:
                    jj = kappa[k] * (rg - q0 / max(kappa[k], wc.KAPPA_SMALL))
                scale = max(abs(lhs), abs(jj), abs(q0))
                # 1e-6 relative (brief) plus the unavoidable rounding of the wall
                # value T_P + refGrad/delta (4 ulps of Tw, times kappa delta): where
                # almost no solids touch the wall (alpha ~ 1e-17) the flux is below
                # the resolution of Tw - T_P
                roundoff = kappa[k] * d * 4 * 2.2e-16 * abs(theta_w[k])
                assert abs(lhs - jj - q0) <= REF_TOL * scale + roundoff, \
                    (where, lhs, jj, q0)
                vib_share = max(vib_share, abs(q0) / scale if scale else 0.0)
                n_checked += 1
    print(f"{n_checked} face values checked; max Q0 share of the wall flux "
          f"{vib_share:.3f}")
    # the vibration term must matter in this check, or it would not test Q0
    assert vib_share > 0.5


@pytest.fixture(scope="module")
def vibration_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("vib")
    common = dict(n_steps=100, write_interval=50, write_precision=17)
    walls_pb = theta_bc("pb", E_WALLS, FREQ, 0.0)   # walls never vibrate here
    cases = {a: (f"a{a:g}", dict(theta_floor=theta_bc("pb", E_FLOOR, FREQ, a), theta_walls=walls_pb))
             for a in AMPLITUDES}
    # zero vibration against stock: with v1912's form of the Johnson-Jackson terms
    stock_form = lambda e_w, f, a: theta_bc("pb", e_w, f, a, "stock")  # noqa: E731
    cases["a0_stock"] = ("a0_stock", dict(theta_floor=stock_form(E_FLOOR, FREQ, 0.0),
                                          theta_walls=stock_form(E_WALLS, FREQ, 0.0)))
    cases["f0"] = ("f0", dict(theta_floor=stock_form(E_FLOOR, 0.0, 1.25e-3),
                              theta_walls=stock_form(E_WALLS, 0.0, 1.25e-3)))
    cases["stock"] = ("stock", dict(theta_floor=theta_bc("stock", E_FLOOR),
                                    theta_walls=theta_bc("stock", E_WALLS)))
    done = in_threads([(run_case, (root, name), {**kw, **common}) for name, kw in cases.values()])
    return dict(zip(cases, done))


def near_floor_theta(case, p):
    theta = wc.internal_field(fu.time_dirs(case)[-1] / "Theta.particles", p.nx * p.ny)
    return math.fsum(theta[:p.nx]) / p.nx   # bottom cell row


def test_theta_near_vibrating_wall_rises_with_vrms(vibration_runs):
    values = []
    for a in AMPLITUDES:
        case, p, run = vibration_runs[a]
        assert run.returncode == 0, fu.tail(run.log)
        values.append(near_floor_theta(case, p))
        print(f"a = {a * 1e3:g} mm, V_rms = {wc.v_rms(FREQ, a):.4f} m/s: "
              f"mean Theta of the bottom row {values[-1]:.4g} m2/s2")
    # strictly increasing with V_rms (brief); 2x margin per step so that noise could
    # not pass it (measured with dissipation consistent: 3.4e-6, 1.27e-3, 7.9e-3)
    for lo, hi in zip(values[:-1], values[1:]):
        assert hi > 2.0 * lo, values


@pytest.mark.parametrize("variant", ["a0_stock", "f0"], ids=["amplitude0", "frequency0"])
def test_no_vibration_reproduces_stock_exactly(vibration_runs, variant):
    case, p, run = vibration_runs[variant]
    case_s, _, run_s = vibration_runs["stock"]
    assert run.returncode == 0 and run_s.returncode == 0
    ncell = p.nx * p.ny
    for t, t_s in zip(fu.time_dirs(case)[1:], fu.time_dirs(case_s)[1:]):
        assert t.name == t_s.name
        for f, kind in (("Theta.particles", "scalar"), ("alpha.particles", "scalar"),
                        ("U.particles", "vector"), ("p", "scalar")):
            a = wc.internal_field(t / f, ncell, kind)
            b = wc.internal_field(t_s / f, ncell, kind)
            if kind == "vector":
                a = [c for v in a for c in v]
                b = [c for v in b for c in v]
            worst = max(rel_diff(x, y) for x, y in zip(a, b))
            assert worst <= FIELD_TOL, (t.name, f, worst)   # 1e-12 (brief)
        for patch, n in (("floor", p.nx), ("walls", 2 * p.ny + p.nx)):
            a = wc.patch_entry(t / "Theta.particles", patch, "value", n)
            b = wc.patch_entry(t_s / "Theta.particles", patch, "value", n)
            assert max(rel_diff(x, y) for x, y in zip(a, b)) <= FIELD_TOL, (t.name, patch)


# ------------------------------------------------------------------ bad input
GOOD_VIB = dict(restitutionCoefficient=E_FLOOR, specularityCoefficient=PHI,
                frequency=FREQ, amplitude=1.25e-3)


def vib_without(key, **override):
    entries = {"type": "pbVibratingWallParticleTheta", **GOOD_VIB, **override}
    entries.pop(key, None)
    return entries


BAD_INPUT = {
    # name: (BoxCase overrides, keyword, field, value text or None for missing)
    "frequency_missing": (dict(theta_floor=vib_without("frequency")),
                          "frequency", "Theta.particles", None),
    "amplitude_missing": (dict(theta_floor=vib_without("amplitude")),
                          "amplitude", "Theta.particles", None),
    "frequency_negative": (dict(theta_floor=vib_without("", frequency=-25)),
                           "frequency", "Theta.particles", "-25"),
    "amplitude_negative": (dict(theta_floor=vib_without("", amplitude=-1e-3)),
                           "amplitude", "Theta.particles", "-0.001"),
    "restitution_above_1": (dict(theta_floor=vib_without("", restitutionCoefficient=1.5)),
                            "restitutionCoefficient", "Theta.particles", "1.5"),
    "dissipation_unknown": (dict(theta_floor=vib_without("", dissipation="rhoFree")),
                            "dissipation", "Theta.particles", "rhoFree"),
    "slip_specularity_zero": (dict(specularity=0.0), "specularityCoefficient",
                              "U.particles", "0"),
    "slip_specularity_above_1": (dict(specularity=1.2), "specularityCoefficient",
                                 "U.particles", "1.2"),
}


@pytest.mark.parametrize("name", sorted(BAD_INPUT))
def test_bad_coefficient_stops_run(tmp_path, name):
    overrides, keyword, field_name, value = BAD_INPUT[name]
    case, p, run = run_case(tmp_path, name, n_steps=2, write_interval=2, **overrides)
    assert run.returncode not in (0, None), fu.tail(run.log)
    assert fu.time_steps(run.log) == [], "stopped at start, before any time step"
    assert "FOAM FATAL IO ERROR" in run.log, fu.tail(run.log)
    msg = run.log.split("FOAM FATAL IO ERROR", 1)[1][:600]
    assert f"'{keyword}'" in msg and "patch floor" in msg and field_name in msg, msg
    if value is None:
        assert "missing" in msg, msg
    else:
        assert f"has value {value}," in msg, msg


def test_slip_specularity_missing_stops_run(tmp_path):
    p = wc.BoxCase(n_steps=2)
    case = wc.write_box_case(tmp_path / "c", p)
    u = case / "0" / "U.particles"
    text = u.read_text()
    assert "specularityCoefficient" in text
    u.write_text("\n".join(ln for ln in text.splitlines()
                           if "specularityCoefficient" not in ln))
    run = wc.run_solver(case, timeout=SOLVER_TIMEOUT, check=False)
    assert run.returncode not in (0, None)
    msg = run.log.split("FOAM FATAL IO ERROR", 1)[-1][:600]
    assert "'specularityCoefficient' missing for patch floor of field U.particles" in msg


# ------------------------------------------------- Coulomb part of the slip wall
TILT_DEG = 20.0             # gravity tilted from the floor normal: a tangential pull
N_STEPS_FRICTION = 200
G_TILT = 9.81
PHI_SLIP = 0.25             # BoxCase's default specularity


@pytest.fixture(scope="module")
def friction_runs(tmp_path_factory):
    """The settled bed under gravity tilted by TILT_DEG against the right wall, the
    slip wall with wall friction angles 0, 2 and 30 degrees."""
    root = tmp_path_factory.mktemp("wallfriction")
    g = (G_TILT * math.sin(math.radians(TILT_DEG)), -G_TILT * math.cos(math.radians(TILT_DEG)), 0.0)
    deltas = (0.0, 2.0, 30.0)
    done = in_threads([(run_case, (root, f"delta{delta:g}"),
                        dict(n_steps=N_STEPS_FRICTION, write_interval=N_STEPS_FRICTION,
                             write_precision=17, write_kinetic_fields=True, gravity=g,
                             wall_friction_angle=delta)) for delta in deltas])
    return dict(zip(deltas, done))


def floor_state(case, p):
    t = fu.time_dirs(case)[-1]
    ncell = p.nx * p.ny
    owners = wc.patch_face_cells(case, "floor")
    get = lambda f, kind="scalar": wc.patch_entry(t / f, "floor", "value", p.nx, kind)  # noqa: E731
    alpha = wc.internal_field(t / "alpha.particles", ncell)
    u = wc.internal_field(t / "U.particles", ncell, "vector")
    return dict(alpha=[alpha[c] for c in owners], u_cell=[u[c][0] for c in owners],
                u_wall=[v[0] for v in get("U.particles", "vector")], nut=get("nut.particles"),
                gs0=get("gs0.particles"), theta=get("Theta.particles"))


def test_wall_friction_holds_the_bed_or_lets_it_slide(friction_runs):
    """Coulomb: the bed pressed on the floor and pulled along it sticks at 30 degrees of
    wall friction (wall velocity exactly 0 under the dense bed) while the bed above
    creeps, and slides freely at 0 degrees (the collisional resistance alone is tiny at
    a near-zero Theta: |u_w| within 1% of the cell's)."""
    for delta, (case, p, run) in friction_runs.items():
        assert run.returncode == 0, fu.tail(run.log)
        s = floor_state(case, p)
        assert min(s["alpha"]) > wc.ALPHA_MIN_FRICTION, delta   # frictional all along
        assert max(abs(u) for u in s["u_cell"]) > 1e-5, delta   # the tilt drives it
    stick = floor_state(*friction_runs[30.0][:2])
    assert max(abs(u) for u in stick["u_wall"]) == 0.0
    free = floor_state(*friction_runs[0.0][:2])
    for uw, up in zip(free["u_wall"], free["u_cell"]):
        assert abs(uw - up) <= 0.01 * abs(up)


def test_wall_friction_slip_matches_closed_form(friction_runs):
    """The floor slip of the 2-degree run against the Johnson-Jackson balance solved in
    Python from the written fields: |u_w| = max(nut D |u_P| - N tan(delta), 0)/(nut D + k),
    k = pi alpha g0 phi sqrt(3 Theta_w)/(6 alphaMax), N = p_f/rho_p (JohnsonJackson's
    pressure, Eq 19), D = 2/dy. The condition ran within the last step on the fields
    before its final corrector, so the written ones differ slightly: 1e-2 relative
    (of the cell speed) and both branches (stick and slip) present."""
    import reference_friction_cohesion as ref
    case, p, _ = friction_runs[2.0]
    s = floor_state(case, p)
    delta = 2.0 / p.dy
    branches = set()
    for k in range(p.nx):
        a = s["alpha"][k]
        n_kin = float(ref.jjs_pressure(a, Fr=0.05, eta=2.0, p=5.0,
                                       alpha_min_friction=wc.ALPHA_MIN_FRICTION,
                                       alpha_max=wc.ALPHA_MAX, alpha_delta_min=0.05)) / wc.RHO_P
        k_c = math.pi * a * s["gs0"][k] * PHI_SLIP * math.sqrt(3 * s["theta"][k]) / (6 * wc.ALPHA_MAX)
        u_p = abs(s["u_cell"][k])
        nu_d = s["nut"][k] * delta
        expected = max(nu_d * u_p - n_kin * math.tan(math.radians(2.0)), 0.0) / (nu_d + k_c)
        assert abs(abs(s["u_wall"][k]) - expected) <= 1e-2 * u_p, k
        branches.add(expected > 0)
    assert branches == {True, False}


# --------------------------------------------------- a part's program: vibration windows
def test_schedule_vibrates_only_within_its_windows(vibration_runs, tmp_path):
    """`schedule ((start end frequency amplitude))`: within a window the wall is the
    constantly vibrated wall, outside it the still one, exactly (1e-12, as the stock
    equivalence above): a window over the first half matches the 1.25 mm run at 0.01 s, a
    window over the second half matches the still run at 0.01 s and is hotter than it by
    the end. A time step belongs to the window of its new time (it is solved there), so
    the windows end at 0.0101 s to take in the step that ends at 0.01 s."""
    common = dict(n_steps=100, write_interval=50, write_precision=17)
    walls_pb = theta_bc("pb", E_WALLS, FREQ, 0.0)
    first = dict(theta_bc("pb", E_FLOOR, 0.0, 0.0), schedule="((0 0.0101 25 1.25e-3))")
    second = dict(theta_bc("pb", E_FLOOR, 0.0, 0.0), schedule="((0.0101 1 25 1.25e-3))")
    runs = {name: run_case(tmp_path, name, theta_floor=bc, theta_walls=walls_pb, **common)
            for name, bc in (("first", first), ("second", second))}
    for name, reference in (("first", 1.25e-3), ("second", 0.0)):
        case, p, run = runs[name]
        case_r, _, run_r = vibration_runs[reference]
        assert run.returncode == 0 and run_r.returncode == 0, fu.tail(run.log)
        t, t_r = fu.time_dirs(case)[1], fu.time_dirs(case_r)[1]
        assert t.name == t_r.name == "0.01"
        a = wc.internal_field(t / "Theta.particles", p.nx * p.ny)
        b = wc.internal_field(t_r / "Theta.particles", p.nx * p.ny)
        assert max(rel_diff(x, y) for x, y in zip(a, b)) <= FIELD_TOL, name
    case, p, _ = runs["second"]
    still_case, _, _ = vibration_runs[0.0]
    heated, still = near_floor_theta(case, p), near_floor_theta(still_case, p)
    print(f"second-half window: bottom-row Theta {heated:.3g} against still {still:.3g}")
    assert heated > 2.0 * still   # the margin of the V_rms test above
