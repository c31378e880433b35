"""Time-varying gravity (paper Eq 31, Eq 34-37) and the centrifugal source (Eq 38) in the
project's twoPhaseEulerFoam (overlay openfoam/solver/twoPhaseEulerFoam/gravityMotion.*),
from real solver runs on tiny cases (gravity_cases.py). About 15 s in all."""

from __future__ import annotations

import math

import numpy as np
import pytest

import foamutil
import gravity_cases as gc

pytestmark = [pytest.mark.solver]

G = 9.81


def _rel(a, b):
    return np.linalg.norm(np.asarray(a) - np.asarray(b)) / np.linalg.norm(b)


def _mean_particle_velocity(time_dir):
    """alpha-weighted mean of U.particles (uniform fields come back as one row)."""
    a = gc.read_field(time_dir / "alpha.particles")
    u = gc.read_field(time_dir / "U.particles")
    n = max(len(a), len(u))
    a, u = np.broadcast_to(a, (n,)), np.broadcast_to(u, (n, 3))
    return (a[:, None] * u).sum(0) / a.sum()


# ------------------------------------------------------------------- (a) g(t) itself
def test_logged_g_matches_eq31_and_eq34_37(tmp_path):
    """The g the solver uses at each step (its 'gravityMotion: t = .. g = (..)' line,
    printed with 15 digits) equals the Python Eq 31 / Eq 34-37 at every step."""
    cases = {
        # Eq 31, consistent form; 20 Hz, 1.25 mm: the paper's vibration (Gamma = 2.0)
        "sinusoidal": ("type sinusoidal; frequency 20; amplitude 1.25e-3;\n",
                       (0.0, -G, 0.0),
                       lambda t: gc.g_sinusoidal(t, (0, -G, 0), 20, 1.25e-3)),
        # Eq 35-37 literally (axis y, default reference direction z)
        "precessing_y": ("type precessing; halfAngle 10; omega 5; centrifugal off;\n",
                         (0.0, -G, 0.0),
                         lambda t: gc.g_precessing_y(t, G, 10, 5)),
        # general axis, checked against a Rodrigues rotation of g(0)
        "precessing_axis": ("type precessing; halfAngle 20; omega 30; axis (1 1 0);\n"
                            "referenceDirection (0 0 1); centrifugal off;\n",
                            (-G / math.sqrt(2), -G / math.sqrt(2), 0.0),
                            lambda t: gc.g_precessing_axis(t, G, 20, 30, (1, 1, 0),
                                                           (0, 0, 1))),
    }
    for name, (gm, g0, ref) in cases.items():
        case = gc.write_case(tmp_path / name, g=g0, end_time=0.04, gravity_motion=gm)
        run = gc.run_solver(case)
        logged = gc.logged_g(run.log)
        steps = foamutil.time_steps(run.log)
        # one line at start-up (t = 0) plus one per time step
        assert len(logged) == len(steps) + 1 == 41, (name, len(logged), len(steps))
        for t, g in logged:
            # tolerance 1e-6 relative (task spec); the print has 15 digits
            assert _rel(g, ref(t)) < 1e-6, (name, t, g, ref(t))
        # the model really varies g (guards against a test passing on constant g)
        gs = np.array([g for _, g in logged])
        assert np.ptp(gs, axis=0).max() > 0.02 * G, name


# ------------------------------------------------------------- (b) stock equivalence
WALLS_SIZE, WALLS_CELLS = (0.04, 0.06, 0.04), (4, 6, 4)


def _blob_alpha():
    c = gc.cell_centres(WALLS_SIZE, WALLS_CELLS)
    return list(np.where((c[:, 1] > 0.03) & (c[:, 0] < 0.03), 0.3, 0.01))


def _max_field_difference(case_a, case_b, time_name):
    """max over all written fields of max|a - b| / max|a|."""
    worst, names = 0.0, []
    for f in sorted((case_a / time_name).iterdir()):
        if f.is_dir():
            continue
        a, b = gc.read_field(f), gc.read_field(case_b / time_name / f.name)
        assert a.shape == b.shape, f.name
        scale = np.max(np.abs(a)) or 1.0
        worst = max(worst, float(np.max(np.abs(a - b)) / scale))
        names.append(f.name)
    assert {"U.particles", "U.air", "p", "p_rgh", "alpha.particles"} <= set(names)
    return worst


@pytest.mark.parametrize("face_momentum", [False, True], ids=["pU", "pUf"])
def test_no_dictionary_is_stock(tmp_path, face_momentum):
    """Without constant/gravityMotion the fields after 20 steps of a falling blob in a
    walled box equal (i) Debian's packaged stock twoPhaseEulerFoam (/usr/bin; correct on
    this Cartesian mesh, notes/openfoam.md) and (ii) a run with precessing gravity of
    half-angle 0 and omega 0 (centrifugal term on, zero): the g update, gh/ghf/p_rgh
    recomputation and the source are then exact no-ops."""
    zero = ("type precessing; halfAngle 0; omega 0; centrifugal on; "
            "particlePhase particles; origin (0.01 0.02 0.03);\n")
    runs = {}
    for name, gm, solver in [("absent", None, None), ("zero", zero, None),
                             ("debian", None, foamutil.PACKAGED_BIN / "twoPhaseEulerFoam")]:
        case = gc.write_case(tmp_path / name, size=WALLS_SIZE, cells=WALLS_CELLS,
                             boundary="walls", alpha=_blob_alpha(), end_time=0.02,
                             gravity_motion=gm, face_momentum=face_momentum)
        run = gc.run_solver(case, solver=solver)
        assert len(foamutil.time_steps(run.log)) == 20
        runs[name] = case
    assert "gravityMotion: no constant/gravityMotion" in \
        (runs["absent"] / "log.twoPhaseEulerFoam").read_text()
    # the blob really moved (the comparison is not between fields at rest)
    assert np.abs(gc.read_field(runs["absent"] / "0.02" / "U.particles")).max() > 0.05
    # tolerance 1e-12 relative (task spec); measured: 0 (bit-identical)
    assert _max_field_difference(runs["absent"], runs["debian"], "0.02") <= 1e-12
    assert _max_field_difference(runs["absent"], runs["zero"], "0.02") <= 1e-12


# ------------------------------------------------------- (c) physics of precession
OMEGA = 5.0
DT = 1e-3
WRITE_TIMES = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]


def test_precessing_gravity_turns_particle_velocity(tmp_path):
    """Dilute heavy particles (alpha 1e-6, 10 mm, 8000 kg/m3: drag under 1% of g) in an
    all-periodic box fall freely under precessing g (omega 5 rad/s, cone axis y).
    The velocity gained between writes, dU, must point along the gravity impulse
    sum_k g(t_k) dt of the Python Eq 35-37 (its horizontal direction is that of
    (sin w t, cos w t) at the interval's mid time: the velocity follows the turning g),
    tilt from the axis by the cone angle, and grow with it (0, 10, 20 deg). Also
    p - p_rgh = rho (g(t) & C) at the written times: gh is recomputed from g(t)."""
    tilts = {}
    centres = gc.cell_centres((0.1, 0.1, 0.1), (3, 3, 3))
    for theta in (0, 10, 20):
        case = gc.write_case(
            tmp_path / f"theta{theta}", end_time=WRITE_TIMES[-1], write_interval=0.05,
            delta_t=DT,
            gravity_motion=f"type precessing; halfAngle {theta}; omega {OMEGA}; "
                           "centrifugal off;\n")
        gc.run_solver(case)
        u_prev, t_prev, tilts[theta] = np.zeros(3), 0.0, []
        for t in WRITE_TIMES:
            tdir = case / f"{t:g}"
            u = _mean_particle_velocity(tdir)
            du = u - u_prev
            # solver steps t_k in (t_prev, t]: implicit in time, g(t_k) acts over step k
            tk = np.arange(round(t_prev / DT) + 1, round(t / DT) + 1) * DT
            impulse = sum(gc.g_precessing_y(s, G, theta, OMEGA) for s in tk) * DT
            # magnitude: buoyancy (1 - rho_mix/rho_p ~ 1 - 1.5e-4) and drag (< 1%)
            # only slow the fall; bound 3% (measured 0.990-0.9997)
            ratio = np.linalg.norm(du) / np.linalg.norm(impulse)
            assert 0.97 < ratio < 1.0001, (theta, t, ratio)
            tilt = math.degrees(math.atan2(math.hypot(du[0], du[2]), -du[1]))
            tilt_ref = math.degrees(math.atan2(math.hypot(impulse[0], impulse[2]),
                                               -impulse[1]))
            # tilt within 0.1 deg of the impulse's (measured <= 0.02 deg)
            assert abs(tilt - tilt_ref) < 0.1, (theta, t, tilt, tilt_ref)
            tilts[theta].append(tilt)
            if theta > 0:
                phase = math.degrees(math.atan2(du[0], du[2]))
                phase_ref = math.degrees(math.atan2(impulse[0], impulse[2]))
                # horizontal direction within 0.5 deg (measured <= 0.12 deg, from drag
                # acting along the lagging velocity)
                assert abs(phase - phase_ref) < 0.5, (theta, t, phase, phase_ref)
            else:
                # no cone: no horizontal motion at all (1e-9 of the fall speed)
                assert math.hypot(u[0], u[2]) < 1e-9 * abs(u[1]), (t, u)
            u_prev, t_prev = u, t

            # p - p_rgh = rho*gh with gh = g(t) & C (hRef = 0): 1e-6 relative
            # (spec tolerance; written with 14 digits, p ~ 1e5 Pa, p - p_rgh ~ 0.1 Pa)
            f = {n: gc.read_field(tdir / n) for n in
                 ("p", "p_rgh", "alpha.particles", "thermo:rho.air",
                  "thermo:rho.particles")}
            a = f["alpha.particles"]
            rho = a * f["thermo:rho.particles"] + (1 - a) * f["thermo:rho.air"]
            expected = rho * (centres @ gc.g_precessing_y(t, G, theta, OMEGA))
            err = np.max(np.abs(f["p"] - f["p_rgh"] - expected)) / np.max(np.abs(expected))
            assert err < 1e-6, (theta, t, err)
    # the tilt grows with the cone angle and equals it (within 0.1 deg, as above)
    mean_tilt = {th: float(np.mean(v)) for th, v in tilts.items()}
    assert mean_tilt[0] < mean_tilt[10] < mean_tilt[20], mean_tilt
    for th in (10, 20):
        # impulse tilt over a 0.05 s interval: atan(tan th * sinc(w dt/2)) ~ th - 0.05 deg
        assert abs(mean_tilt[th] - th) < 0.2, mean_tilt


CF_SIZE, CF_CELLS = (0.2, 0.1, 0.2), (6, 2, 6)
CF_OMEGA, CF_ORIGIN, CF_AXIS = 10.0, (0.09, 0.0, 0.11), (0, 1, 0)


@pytest.mark.parametrize("face_momentum", [False, True], ids=["pU", "pUf"])
def test_centrifugal_source(tmp_path, face_momentum):
    """g = 0, omega = 10 rad/s about y through (0.09, 0, 0.11), particles and air at
    rest in a slip-walled box, 10 steps (omega t = 0.1). The written source field equals
    the Python alpha rho omega^2 r_perp (Eq 38), and the particles accelerate radially
    outward as omega^2 r while the air (no source) stays at rest."""
    gm = (f"type precessing; halfAngle 0; omega {CF_OMEGA}; centrifugal on; "
          f"particlePhase particles; origin ({' '.join(map(str, CF_ORIGIN))}); "
          "rotationAxis (0 1 0); writeCentrifugalSource on;\n")
    case = gc.write_case(tmp_path / "cf", size=CF_SIZE, cells=CF_CELLS, boundary="walls",
                         g=(0, 0, 0), end_time=0.01, gravity_motion=gm,
                         face_momentum=face_momentum)
    gc.run_solver(case)
    t = 0.01
    tdir = case / "0.01"
    c = gc.cell_centres(CF_SIZE, CF_CELLS)
    acc = gc.centrifugal_acceleration(c, CF_OMEGA, CF_AXIS, CF_ORIGIN)
    alpha = gc.read_field(tdir / "alpha.particles")
    rho_p = 8000.0  # rhoConst of gravity_cases.write_case
    source = gc.read_field(tdir / "centrifugalSource.particles")
    expected = alpha[:, None] * rho_p * acc
    err = np.linalg.norm(source - expected, axis=1) / np.linalg.norm(expected, axis=1)
    assert err.max() < 1e-6, err.max()  # spec tolerance; measured 2e-13

    u = gc.read_field(tdir / "U.particles")
    # wall-adjacent cells excluded: with faceMomentum the velocity there is rebuilt
    # from face fluxes that vanish on the wall (about 0.4 of the interior value)
    interior = ((c[:, 0] > CF_SIZE[0] / 6) & (c[:, 0] < CF_SIZE[0] * 5 / 6)
                & (c[:, 2] > CF_SIZE[2] / 6) & (c[:, 2] < CF_SIZE[2] * 5 / 6))
    radial = np.einsum("ij,ij->i", u, acc) / np.linalg.norm(acc, axis=1)
    ratio = radial / (np.linalg.norm(acc, axis=1) * t)
    # |U| = omega^2 r t within 1% (the exact Eulerian free solution omega r tanh(omega t)
    # is 0.33% lower; measured ratio 0.99999: the stock MULES keeps uniform alpha
    # uniform, so the convective term stays ~0)
    assert np.all(np.abs(ratio[interior] - 1) < 0.01), ratio[interior]
    # outward everywhere, and no axial (y) motion
    assert np.all(radial > 0)
    assert np.abs(u[:, 1]).max() < 1e-9 * np.abs(radial).max()
    cosang = radial / np.linalg.norm(u, axis=1)
    assert np.degrees(np.arccos(np.clip(cosang[interior], -1, 1))).max() < 0.01
    # the air gets no centrifugal source (paper: air neglected); only drag/continuity
    u_air = gc.read_field(tdir / "U.air")
    assert np.abs(u_air).max() < 1e-4 * np.abs(radial).max()


# -------------------------------------------------------------- (d) input checking
@pytest.mark.parametrize("entry, message", [
    ("halfAngle 95; omega 1;", "halfAngle = 95 deg is outside [0, 90)"),
    ("halfAngle -1; omega 1;", "halfAngle = -1 deg is outside [0, 90)"),
    ("halfAngle 90; omega 1;", "halfAngle = 90 deg is outside [0, 90)"),
    ("halfAngle 10; omega -1;", "omega = -1 rad/s must be >= 0"),
    ("halfAngle 10;", "omega"),
])
def test_bad_input_is_fatal_before_first_step(tmp_path, entry, message):
    case = gc.write_case(tmp_path / "bad", end_time=0.01,
                         gravity_motion=f"type precessing; {entry} centrifugal off;\n")
    run = gc.run_solver(case, check=False)
    assert run.returncode not in (0, None), run.returncode
    assert "FOAM FATAL IO ERROR" in run.log and message in run.log, foamutil.tail(run.log)
    assert "gravityMotion" in run.log
    assert foamutil.time_steps(run.log) == []  # stopped before the first time step


# ------------------------------------------------ (e) a part's program of steps
PROGRAM_STEPS = [  # (duration s, gravity direction, half-angle deg, omega rad/s)
    (0.010, (0, -1, 0), 0, 0),
    (0.015, (1, 0, 0), 15, 40),
    (0.015, (0, 0.6, 0.8), 0, 0),
]


def _g_program(t, gmag, steps):
    """The program's g at t, built from the Python references above: step k holds
    [t_k, t_k + duration), a still step points gravity along its direction, a precessing
    step turns the cone about -direction with the step's own clock t - t_k."""
    start = 0.0
    for k, (duration, direction, half, omega) in enumerate(steps):
        end = start + duration
        if t < end - 1e-9 or k == len(steps) - 1:
            d = np.asarray(direction, float) / np.linalg.norm(direction)
            if half == 0:
                return gmag * d
            # default reference direction of gravityMotion.H: z unless the axis is along z
            ref = (0, 0, 1) if np.linalg.norm(np.cross(-d, (0, 0, 1))) > 1e-6 else (1, 0, 0)
            return gc.g_precessing_axis(t - start, gmag, half, omega, -d, ref)
        start = end
    raise AssertionError("unreachable")


def _program_dict(steps, extra=""):
    body = " ".join(
        f"{{ duration {dur}; direction ({' '.join(map(str, d))}); halfAngle {h}; omega {w}; }}"
        for dur, d, h, w in steps)
    return f"type program; steps ( {body} ); {extra}\n"


def test_program_steps_set_g_piecewise(tmp_path):
    """type program: the logged g at every step equals the piecewise reference within 1e-6
    (relative), switching direction at the step boundaries (t = 0.01 belongs to the
    precessing step, t = 0.025 to the last), the precessing step turning 40 rad/s x 0.015 s
    = 0.6 rad from its reference azimuth."""
    gm = _program_dict(PROGRAM_STEPS, "centrifugal off;")
    case = gc.write_case(tmp_path / "program", g=(0, -G, 0), end_time=0.04, gravity_motion=gm)
    run = gc.run_solver(case)
    logged = gc.logged_g(run.log)
    assert len(logged) == 41, len(logged)
    for t, g in logged:
        assert _rel(g, _g_program(t, G, PROGRAM_STEPS)) < 1e-6, (t, g)
    by_step = {round(t, 6): np.asarray(g) for t, g in logged}
    assert _rel(by_step[0.009], (0, -G, 0)) < 1e-6
    # the precessing step starts at its cone's reference azimuth: |g| along z is G sin 15
    assert abs(by_step[0.01][2] - G * math.sin(math.radians(15))) < 1e-6 * G
    assert _rel(by_step[0.03], (0, 0.6 * G, 0.8 * G)) < 1e-6
    assert "program of 3 steps, 0.04 s" in run.log


def test_program_centrifugal_source_follows_the_step(tmp_path):
    """Eq 38 under a program: during a precessing step the written source is alpha rho
    omega_k^2 r_perp about that step's axis (-direction) through the origin; in a still
    step after it, none."""
    steps = [(0.01, (0, -1, 0), 0, CF_OMEGA), (0.01, (0, -1, 0), 0, 0)]
    origin = " ".join(map(str, CF_ORIGIN))
    gm = _program_dict(steps, f"particlePhase particles; origin ({origin}); "
                              "writeCentrifugalSource on;")
    case = gc.write_case(tmp_path / "cf", size=CF_SIZE, cells=CF_CELLS, boundary="walls",
                         g=(0, -G, 0), end_time=0.02, write_interval=0.005, gravity_motion=gm)
    gc.run_solver(case)
    c = gc.cell_centres(CF_SIZE, CF_CELLS)
    acc = gc.centrifugal_acceleration(c, CF_OMEGA, (0, 1, 0), CF_ORIGIN)
    # a time step is solved at its new time, so t = 0.01 is already the still step's
    tdir = case / "0.005"
    alpha = gc.read_field(tdir / "alpha.particles")
    source = gc.read_field(tdir / "centrifugalSource.particles")
    expected = alpha[:, None] * 8000.0 * acc
    err = np.linalg.norm(source - expected, axis=1) / np.linalg.norm(expected, axis=1)
    assert err.max() < 1e-6, err.max()
    # in the still step the source is zero (W = 0)
    still = gc.read_field(case / "0.02" / "centrifugalSource.particles")
    assert np.abs(still).max() < 1e-12 * np.abs(expected).max()


@pytest.mark.parametrize("entry, message", [
    ("steps ( );", "steps is empty"),
    ("steps ( { duration 0; direction (0 -1 0); } );", "step 0 has duration 0 s (allowed > 0)"),
    ("steps ( { duration 1; direction (0 -1 0); halfAngle 90; } );", "halfAngle 90 deg (allowed [0, 90))"),
    ("steps ( { duration 1; direction (0 0 0); } );", "direction = (0 0 0) has no direction"),
])
def test_program_bad_input_is_fatal_before_first_step(tmp_path, entry, message):
    case = gc.write_case(tmp_path / "bad", end_time=0.01,
                         gravity_motion=f"type program; {entry} centrifugal off;\n")
    run = gc.run_solver(case, check=False)
    assert run.returncode not in (0, None), run.returncode
    assert "FOAM FATAL IO ERROR" in run.log and message in run.log, foamutil.tail(run.log)
    assert foamutil.time_steps(run.log) == []
