"""Srivastava-Sundaresan frictional stress (paper Eq 32) and cohesion (Eq 25-27) of
libpowderbenchGranular, checked in real twoPhaseEulerFoam runs:

- the fields the models write (nuFric.particles, pCohesive.particles,
  nuCohesive.particles) against the independent Python reference
  (reference_friction_cohesion.py) at the alpha, grad U, grad alpha and Theta the same
  run wrote (tiny 8 x 8 sheared box, one time step);
- physics: Srivastava-Sundaresan below Schaeffer where Theta > 0, identical at
  Theta = 0; cohesion slows the discharge of a small 2-D silo;
- robustness: bad coefficients stop the run at start; Theta = 0, alpha = 0 and
  alpha > alphaMax give finite values.
Case generators: friction_cases.py. Cost: about 10 s in all (2 cores).
"""

from __future__ import annotations

import math
import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import foamutil as fu
import friction_cases as fc
import reference_friction_cohesion as ref

pytestmark = [pytest.mark.solver]

D_P = 4e-5            # particle diameter [m]: AM powder size (paper: 34-42 um)
RHO_S = 2700.0        # AlSi10Mg [kg/m3] (paper section 3.1)
RTOL = 1e-6           # field versus Python reference (issue: 1e-6 relative)
C0 = 7.5              # paper's calibrated C0 for AlSi10Mg
# Inter-particle force for the real-run checks: van der Waals between smooth 40 um
# spheres, A d/(24 z0^2) with A ~ 1.5e-19 J, z0 = 0.4 nm. With the brief's example
# 1.1e-8 N the silo discharge changed by only ~0.3 % in 0.1 s (measured), below what a
# test can tell from numerics; 1.6e-6 N is a strongly cohesive powder.
FIP = 1.6e-6
FR = fc.FRICTION
# mu(I) of glass beads, Jop, Forterre & Pouliquen 2006 (Nature 441): tan 20.9, tan 32.76, 0.279
MU_I = dict(muS=0.382, mu2=0.643, I0=0.279)
# 0.4 mm beads: in the box's shear (20/s) and pressures (2-1600 Pa) the inertial number
# spans 0.01-0.3, both sides of the regularised branch's bound (I_N1 ~ 0.019)
D_MU_I = 4e-4


def _solve(case: Path, timeout: float = 60, check: bool = True) -> fu.FoamRun:
    fu.run_foam(["blockMesh"], case, timeout=60)
    run = fu.run_foam(["twoPhaseEulerFoam"], case, timeout=timeout, check=check)
    assert "could not load" not in run.log.lower(), fu.tail(run.log)
    return run


def _box_fields(case: Path) -> dict:
    t = fc.last_time_dir(case)
    n = fc.BOX_N ** 2
    out = {
        "alpha": np.array(fc.read_field(t / "alpha.particles")),
        "theta": np.array(fc.expand(fc.read_field(t / "Theta.particles"), n)),
        "grad_u": np.array(fc.read_field(t / "grad(U.particles)", "tensor")),
        "grad_alpha": np.array(fc.read_field(t / "grad(alpha.particles)", "vector")),
        "nu_fric": np.array(fc.expand(fc.read_field(t / "nuFric.particles"), n)),
        "nu_fric_text": (t / "nuFric.particles").read_text().split("internalField")[1],
    }
    for key, name in (("p_c", "pCohesive.particles"), ("nu_c", "nuCohesive.particles")):
        if (t / name).exists():
            out[key] = np.array(fc.expand(fc.read_field(t / name), n))
    return out


def _jjs_pressure(alpha):
    return ref.jjs_pressure(alpha, Fr=FR["Fr"], eta=FR["eta"], p=FR["p"],
                            alpha_min_friction=fc.ALPHA_MIN_FRICTION,
                            alpha_max=fc.ALPHA_MAX, alpha_delta_min=FR["alphaDeltaMin"])


def _u_t():
    return ref.terminal_velocity(D_P, RHO_S, fc.RHO_AIR, fc.MU_AIR, fc.G)


def _alpha_with_floors(x, y):
    """Box alpha with a row at 0.9 (> alphaMax: the 1 - alpha floor; alpha = 1 itself
    stops the stock solver earlier, its drag divides by the gas fraction) and the top
    two rows empty (alpha = 0)."""
    row = int(y / (fc.BOX_L / fc.BOX_N))
    return 0.9 if row == 2 else (0.0 if row >= 6 else fc.box_alpha(x, y))


BOX_RUNS = {
    "ss": dict(friction=fc.friction_block("SrivastavaSundaresan")),
    "jjs": dict(friction=fc.friction_block("JohnsonJacksonSchaeffer")),
    "ss_theta0": dict(friction=fc.friction_block("SrivastavaSundaresan"),
                      fv_options=fc.theta_constraint(0.0)),
    "jjs_theta0": dict(friction=fc.friction_block("JohnsonJacksonSchaeffer"),
                       fv_options=fc.theta_constraint(0.0)),
    "mui": dict(friction=fc.friction_block("muI", {**FR, **MU_I}), d=D_MU_I),
    "mui_unregularised": dict(friction=fc.friction_block(
        "muI", {**FR, **MU_I, "regularised": 0}), d=D_MU_I),
    "cohesive": dict(friction=fc.cohesive_block(C0, FIP)),
    "cohesive_floors": dict(friction=fc.cohesive_block(C0, FIP),
                            fv_options=fc.theta_constraint(0.0),
                            alpha_of=_alpha_with_floors),
}


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    """One time step of each BOX_RUNS variant of the sheared box; fields by name."""
    root = tmp_path_factory.mktemp("box")

    def run(name):
        case = fc.write_shear_box(root / name, **{"d": D_P, "rho_s": RHO_S, **BOX_RUNS[name]})
        log = _solve(case).log
        return name, log, _box_fields(case)

    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(run, BOX_RUNS))
    return {name: dict(fields, log=log) for name, log, fields in results}


# ------------------------------------------------------------------- reference
def test_terminal_velocity_reference_limits():
    """The reference u_t (Eq 27 + Eq 14) against closed forms in its two limits."""
    mu, rho_g, g = fc.MU_AIR, fc.RHO_AIR, fc.G
    d = 5e-6  # Re ~ 0.01: Stokes law within the Schiller-Naumann correction
    stokes = (RHO_S - rho_g) * g * d**2 / (18 * mu)
    re = rho_g * d * stokes / mu
    # C_d = 24/Re (1 + 0.15 Re^0.687) => u = u_Stokes/(1 + 0.15 Re^0.687) to first order
    assert ref.terminal_velocity(d, RHO_S, rho_g, mu, g) == pytest.approx(
        stokes / (1 + 0.15 * re**0.687), rel=1e-3)
    d = 0.02  # Re >> 1000: C_d = 0.44, u = sqrt(4/3 (rho_s - rho_g)/rho_g d g/0.44)
    newton = math.sqrt(4 / 3 * (RHO_S - rho_g) / rho_g * d * g / 0.44)
    assert ref.terminal_velocity(d, RHO_S, rho_g, mu, g) == pytest.approx(newton, rel=1e-12)


# --------------------------------------------------------- Srivastava-Sundaresan
def test_srivastava_sundaresan_nu_matches_reference(box):
    f = box["ss"]
    # preconditions: every cell frictional (alpha > alphaMinFriction), Theta > 0
    assert f["alpha"].min() > fc.ALPHA_MIN_FRICTION
    assert f["theta"].min() > 0
    assert "Selecting frictionalStressModel SrivastavaSundaresan" in f["log"]
    expected = ref.srivastava_sundaresan_nu(_jjs_pressure(f["alpha"]) / RHO_S,
                                            f["grad_u"], f["theta"], D_P, FR["phi"])
    # 1e-6 relative: the tolerance for model fields versus the reference
    np.testing.assert_allclose(f["nu_fric"], expected, rtol=RTOL, atol=0)


def test_srivastava_sundaresan_below_schaeffer_equal_at_zero_theta(box):
    ss, jjs = box["ss"], box["jjs"]
    # Same state before the friction model acts (it is evaluated last in the step)
    np.testing.assert_array_equal(ss["theta"], jjs["theta"])
    assert ss["theta"].min() > 0
    ratio = ss["nu_fric"] / jjs["nu_fric"]
    # Theta > 0: strictly lower (paper 3.2.4: Theta/d^2 adds to the strain rate) ...
    assert ratio.max() < 1
    # ... by exactly sqrt(S:S/(S:S + Theta/d^2)) (SMALL-free ratio; 1e-6 relative)
    ss2 = ref.deviatoric_norm2(ss["grad_u"])
    np.testing.assert_allclose(ratio, np.sqrt(ss2 / (ss2 + ss["theta"] / D_P**2)),
                               rtol=RTOL)
    # Theta = 0 (held by a fixed-value constraint): the two models are the same formula,
    # bit for bit (compared as written text, 17 digits)
    ss0, jjs0 = box["ss_theta0"], box["jjs_theta0"]
    assert ss0["theta"].max() == 0 and jjs0["theta"].max() == 0
    assert ss0["nu_fric"].min() > 0
    assert ss0["nu_fric_text"] == jjs0["nu_fric_text"]


# ------------------------------------------------------------------------ mu(I)
def test_mu_i_well_posedness_bound_matches_log():
    """The C++ prints I_N1 and A; the reference finds the root of C(I) independently."""
    i_n1 = ref.mu_i_lower_bound(MU_I["muS"], MU_I["mu2"], MU_I["I0"])
    assert ref.well_posedness_c(0.5 * i_n1, MU_I["muS"], MU_I["mu2"], MU_I["I0"]) > 0
    assert ref.well_posedness_c(2.0 * i_n1, MU_I["muS"], MU_I["mu2"], MU_I["I0"]) < 0
    # Barker & Gray 2017 (section 6) report I_N1 of order 1e-2 for Jop's glass beads
    assert 1e-3 < i_n1 < 0.1


@pytest.mark.parametrize("name,regularised", [("mui", True), ("mui_unregularised", False)])
def test_mu_i_nu_matches_reference(box, name, regularised):
    f = box[name]
    assert f["alpha"].min() > fc.ALPHA_MIN_FRICTION
    assert "Selecting frictionalStressModel muI" in f["log"]
    logged = re.search(r"IN1 ([0-9.eE+-]+), A ([0-9.eE+-]+)", f["log"])
    i_n1 = ref.mu_i_lower_bound(MU_I["muS"], MU_I["mu2"], MU_I["I0"])
    assert float(logged.group(1)) == pytest.approx(i_n1, rel=1e-6)
    p_kin = _jjs_pressure(f["alpha"]) / RHO_S
    nu, inertial = ref.mu_i_nu(p_kin, f["grad_u"], D_MU_I, MU_I["muS"], MU_I["mu2"], MU_I["I0"])
    if not regularised:
        gamma = np.sqrt(2.0 * ref.deviatoric_norm2(f["grad_u"]))
        nu = ref.mu_jop(inertial, MU_I["muS"], MU_I["mu2"], MU_I["I0"]) * p_kin / (gamma + ref.SMALL)
    # the box must test both branches of the regularised law
    assert inertial.min() < i_n1 < inertial.max()
    np.testing.assert_allclose(f["nu_fric"], nu, rtol=RTOL, atol=0)


def test_mu_i_regularisation_lowers_friction_only_below_bound(box):
    """Below I_N1 the regularised mu is below Jop's (it tends to 0 as I -> 0), above it
    the two laws are the same numbers."""
    reg, jop = box["mui"], box["mui_unregularised"]
    _, inertial = ref.mu_i_nu(_jjs_pressure(reg["alpha"]) / RHO_S, reg["grad_u"], D_MU_I,
                              MU_I["muS"], MU_I["mu2"], MU_I["I0"])
    i_n1 = ref.mu_i_lower_bound(MU_I["muS"], MU_I["mu2"], MU_I["I0"])
    low = inertial < i_n1
    assert (reg["nu_fric"][low] < jop["nu_fric"][low]).all()
    np.testing.assert_allclose(reg["nu_fric"][~low], jop["nu_fric"][~low], rtol=1e-12)


# ------------------------------------------------------------------- cohesion
def test_cohesion_fields_match_reference(box):
    f = box["cohesive"]
    assert f["alpha"].min() > fc.ALPHA_MIN_FRICTION and f["theta"].min() > 0
    mag_grad_alpha = np.linalg.norm(f["grad_alpha"], axis=1)
    assert mag_grad_alpha.min() > 0
    u_t = _u_t()
    p_c = ref.cohesive_pressure(C0=C0, Fip=FIP, theta=f["theta"], u_t=u_t, d=D_P,
                                mag_grad_alpha=mag_grad_alpha, alpha=f["alpha"],
                                alpha_min_friction=fc.ALPHA_MIN_FRICTION)
    nu_c = ref.cohesive_nu(C0=C0, Fip=FIP, u_t=u_t, d=D_P, alpha=f["alpha"],
                           mag_grad_alpha=mag_grad_alpha, alpha_max=fc.ALPHA_MAX,
                           rho_s=RHO_S)
    # 1e-6 relative for each written field (issue tolerance)
    np.testing.assert_allclose(f["p_c"], p_c, rtol=RTOL, atol=0)
    np.testing.assert_allclose(f["nu_c"], nu_c, rtol=RTOL, atol=0)
    # nuFric = wrapped Schaeffer viscosity of (p_f + p_c) + nu_c
    nu_fric = ref.schaeffer_nu((_jjs_pressure(f["alpha"]) + p_c) / RHO_S, f["grad_u"],
                               FR["phi"]) + nu_c
    np.testing.assert_allclose(f["nu_fric"], nu_fric, rtol=RTOL, atol=0)
    # and cohesion raised it above the plain JJS run in every cell
    assert (f["nu_fric"] > box["jjs"]["nu_fric"]).all()


def test_cohesion_floors_theta_zero_empty_and_overpacked_cells(box):
    f = box["cohesive_floors"]
    alpha = f["alpha"]
    assert f["theta"].max() == 0
    assert alpha.min() == 0 and alpha.max() > fc.ALPHA_MAX  # both floors exercised
    for key in ("p_c", "nu_c", "nu_fric"):
        assert np.isfinite(f[key]).all(), key
    assert f["p_c"].max() == 0                      # p_c ~ sqrt(Theta) = 0
    mag_grad_alpha = np.linalg.norm(f["grad_alpha"], axis=1)
    nu_c = ref.cohesive_nu(C0=C0, Fip=FIP, u_t=_u_t(), d=D_P, alpha=alpha,
                           mag_grad_alpha=mag_grad_alpha, alpha_max=fc.ALPHA_MAX,
                           rho_s=RHO_S)
    np.testing.assert_allclose(f["nu_c"], nu_c, rtol=RTOL, atol=0)   # issue tolerance
    assert (f["nu_c"][alpha == 0] == 0).all()       # alpha factor: none in empty cells
    assert (f["nu_c"][alpha > fc.ALPHA_MAX] > 0).all()


# ------------------------------------------------------------ bad coefficients
BAD = [
    ("SrivastavaSundaresan missing phi",
     fc.friction_block("SrivastavaSundaresan", {k: v for k, v in FR.items() if k != "phi"}),
     ["SrivastavaSundaresan", "'phi'", "missing"]),
    ("SrivastavaSundaresan negative Fr",
     fc.friction_block("SrivastavaSundaresan", dict(FR, Fr=-0.05)),
     ["SrivastavaSundaresan", "'Fr'", "-0.05"]),
    ("SrivastavaSundaresan zero alphaDeltaMin",
     fc.friction_block("SrivastavaSundaresan", dict(FR, alphaDeltaMin=0)),
     ["SrivastavaSundaresan", "'alphaDeltaMin'", "> 0"]),
    ("cohesive negative Fip", fc.cohesive_block(C0, -1e-8),
     ["cohesive", "'Fip'", "-1e-08"]),
    ("cohesive missing C0",
     fc.cohesive_block(C0, FIP).replace(f"C0 {C0!r};", ""),
     ["cohesive", "'C0'", "missing"]),
]


@pytest.mark.parametrize("friction,words", [(f, w) for _, f, w in BAD],
                         ids=[name for name, _, _ in BAD])
def test_bad_coefficient_stops_run_at_start(tmp_path, friction, words):
    case = fc.write_shear_box(tmp_path / "case", friction=friction, d=D_P, rho_s=RHO_S)
    run = _solve(case, timeout=60, check=False)
    assert run.returncode not in (0, None), fu.tail(run.log)
    assert "FOAM FATAL IO ERROR" in run.log, fu.tail(run.log)
    assert not fu.time_steps(run.log), "must stop before the first time step"
    for word in words:  # keyword, model and value named in the message
        assert word in run.log, (word, fu.tail(run.log))


# ------------------------------------------------------------------------ silo
def test_cohesion_slows_silo_discharge(tmp_path):
    """0.1 s of a 440-cell 2-D silo (2 mm orifice, d = 40 um) with and without
    cohesion: more solids must remain with cohesion."""
    variants = {"plain": fc.friction_block("JohnsonJacksonSchaeffer"),
                "cohesive": fc.cohesive_block(C0, FIP)}

    def run(name):
        case = fc.write_silo(tmp_path / name, friction=variants[name], d=D_P,
                             rho_s=RHO_S, end_time=0.1)
        fu.run_foam(["blockMesh"], case, timeout=60)
        fu.run_foam(["setFields"], case, timeout=60)
        fu.run_foam(["twoPhaseEulerFoam"], case, timeout=150)
        return name, case

    with ThreadPoolExecutor(2) as pool:
        cases = dict(pool.map(run, variants))
    area = fc.SILO_CELL ** 2
    result = {}
    for name, case in cases.items():
        times = fu.time_dirs(case)
        m0 = fc.mass_per_depth(fc.read_field(times[0] / "alpha.particles"), RHO_S, area)
        alpha = fc.read_field(times[-1] / "alpha.particles")
        assert abs(float(times[-1].name) - 0.1) < 1e-9
        m = fc.mass_per_depth(alpha, RHO_S, area)
        out_bottom = fc.outflow_per_depth(case, "bottom")
        out_top = fc.outflow_per_depth(case, "top")
        # mass balance (notes/openfoam.md: check it every run): initial = left + out,
        # 1e-3 of the initial mass (MULES is conservative; the outflow is summed
        # step-wise from the written fluxes)
        assert m + out_bottom + out_top == pytest.approx(m0, rel=1e-3), name
        assert max(alpha) < 1 and min(alpha) >= -1e-6, name
        result[name] = dict(m0=m0, m=m, out_bottom=out_bottom, out_top=out_top)
    plain, coh = result["plain"], result["cohesive"]
    print({k: {q: round(v, 6) for q, v in r.items()} for k, r in result.items()})
    # the discharge has started (plain: about 0.012 kg/m out of 0.062 measured)
    assert plain["out_bottom"] > 0.1 * plain["m0"]
    # cohesion: more mass left in the domain, less discharged through the orifice
    # (measured: 0.0588 vs 0.0495 kg/m left, 0.0035 vs 0.0120 kg/m discharged, of
    # 0.0624 kg/m; the assertion asks for a margin of 5 % of the initial mass)
    assert coh["m"] > plain["m"] + 0.05 * plain["m0"]
    assert coh["out_bottom"] < plain["out_bottom"]
