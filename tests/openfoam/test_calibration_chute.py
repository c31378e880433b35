"""The continuum's calibration chute in real twoPhaseEulerFoam runs (about 15 s of CPU
each): a periodic layer on a rough base driven along the slope by pbSlopeForce, with
Jop, Forterre & Pouliquen's (2006) glass-bead mu(I) (mu_s 0.382, mu_2 0.643, I0 0.279).

- At 15 deg (tan 0.27 < mu_s) mu(I) stops the layer: released from the fill's uniform
  packing it first slides (no frictional stress until it shears), then decelerates, to
  under half its peak speed within 0.3 s. It does not stop dead: the frictional
  viscosity is capped (maxNut), so a layer below mu_s creeps.
- At 40 deg (tan 0.84 > mu_2) no steady flow exists: the layer accelerates at least at
  half the Coulomb rate g (sin - mu_2 cos) = 1.47 m/s2 (half: its shear still builds up
  from rest over the first tenth of a second).
- The run is periodic: the mass in the domain stays the fill's (no patch drains it).
- The closures' pressure carries the sheared layer's weight only with the g0prime that is
  the derivative of v1912's capped g0 (openfoam/src/pbCappedRadial).
"""
import math

import pytest

from powderbench.calibration import continuum_chute as cc
from powderbench.calibration.powder import load_powder
from powderbench.runs import read_timeseries

from at_once import at_once

pytestmark = [pytest.mark.solver, pytest.mark.slow]

JOP = {"mu_s": 0.382, "mu_2": 0.643, "I0": 0.279, "source": "Jop et al. 2006"}
TIME_S = 0.3


@pytest.fixture(scope="module")
def beads():
    return load_powder("glass_beads_3mm")


#: every chute run of the module, (angle deg, closure, simulated time s), longest first
RUNS = [(26.0, "muITotalPressure", 1.0), (26.0, "muITotalPressureCappedG0", 1.0),
        (15.0, "muI", TIME_S), (15.0, "muITotalPressure", TIME_S), (40.0, "muI", TIME_S)]


@pytest.fixture(scope="module")
def chutes(beads):
    """Each run made fresh once for the module (the 15 deg mu(I) run serves three tests),
    two at a time, each in a process of its own (tests/at_once.py)."""
    cc.library_ready()      # built once here, not by two runs at once
    done = at_once([(cc.run_chute, (beads, JOP, angle),
                     dict(holdup_kg_m2=40.0, packing=0.58, simulated_time_s=time_s, window_s=0.05,
                          force=True, closure=closure)) for angle, closure, time_s in RUNS])
    return dict(zip(RUNS, done))


def _run(chutes, angle, closure="muI", time_s=TIME_S):
    return chutes[(angle, closure, time_s)]


def test_below_mu_s_the_layer_is_stopped(beads, chutes):
    rec = _run(chutes, 15.0)
    assert rec.complete, rec.message
    ts = read_timeseries(cc.run_dir(f"calibration/{beads.name}", "continuum", "chute_15deg"))
    u = ts.mean_velocity_m_s
    assert u.iloc[-1] < 0.5 * u.max()
    last = ts[ts.t_s >= TIME_S - 0.1].mean_velocity_m_s
    assert last.iloc[-1] < last.iloc[0]
    assert rec.extra["mass_balance_error"] < 1e-3


def test_above_mu_2_the_layer_accelerates_and_keeps_its_mass(beads, chutes):
    rec = _run(chutes, 40.0)
    assert rec.complete, rec.message
    ts = read_timeseries(cc.run_dir(f"calibration/{beads.name}", "continuum", "chute_40deg"))
    th = math.radians(40.0)
    coulomb = 9.81 * (math.sin(th) - JOP["mu_2"] * math.cos(th))
    late = ts[ts.t_s >= 0.1]
    accel = (late.mean_velocity_m_s.iloc[-1] - late.mean_velocity_m_s.iloc[0]) / \
        (late.t_s.iloc[-1] - late.t_s.iloc[0])
    assert accel > 0.5 * coulomb
    assert rec.extra["mass_balance_error"] < 1e-3


def test_the_profile_script_carries_the_layers_weight(beads, chutes):
    # scripts/chute-profile.py (the README's profile): the weight above the first row's
    # centre plus that half row is the layer's filled hold-up (its initial mass over the
    # base area: the fill is whole cells), rho_s g cos(theta) int alpha dz = m_A g
    # cos(theta), to 1% (the run's mass balance and the script's integration)
    import subprocess
    import sys
    from powderbench.paths import REPO
    rec = _run(chutes, 15.0)
    assert rec.complete, rec.message
    out = subprocess.run([sys.executable, str(REPO / "scripts/chute-profile.py"),
                          str(cc.run_dir(f"calibration/{beads.name}", "continuum", "chute_15deg"))],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    dz = float(out[0].split(", ")[-1].split(" mm")[0]) * 1e-3
    first = out[2].split()
    alpha, weight = float(first[1]), float(first[4])
    total = weight + 0.5 * alpha * dz * 2500.0 * 9.81 * math.cos(math.radians(15.0))
    d = beads.material.mean_diameter_m
    holdup = rec.extra["initial_mass_kg"] / (cc.COLUMNS * cc.CELL_DIAMETERS * d * 10 * d)
    assert abs(total / (holdup * 9.81 * math.cos(math.radians(15.0))) - 1) < 0.01, (out[:4], holdup)


def test_mu_i_on_the_whole_pressure_stops_the_layer_below_mu_s(beads, chutes):
    """openfoam/src/pbMuITotalPressure: the solver selects it (its log says so) and
    at 15 deg it stops the layer as mu(I) does; since its yield stress is mu(I) times the
    frictional plus the kinetic pressure, the layer ends slower than with the engine's
    mu(I) on the frictional pressure alone (measured: 0.012 against 0.021 m/s after 0.3 s)."""
    rec = _run(chutes, 15.0, "muITotalPressure")
    assert rec.complete, rec.message
    assert rec.extra["closure"] == "muITotalPressure" and not cc.stale(rec)
    out = cc.run_dir(f"calibration/{beads.name}", "continuum", cc.level_name(15.0, "dem", "muITotalPressure"))
    assert "muITotalPressure: mu(I) on the frictional plus Lun's kinetic pressure" in \
        (out / "case" / "log.twoPhaseEulerFoam").read_text()
    u = read_timeseries(out).mean_velocity_m_s
    assert u.iloc[-1] < 0.5 * u.max()
    assert rec.extra["mass_balance_error"] < 1e-3
    base = _run(chutes, 15.0)
    u_base = read_timeseries(cc.run_dir(f"calibration/{beads.name}", "continuum", "chute_15deg")).mean_velocity_m_s
    assert base.complete and u.iloc[-1] < u_base.iloc[-1]


def _base_row(beads, angle, closure):
    """The profile script's first row of a chute run: (its columns by name)."""
    import subprocess
    import sys
    from powderbench.paths import REPO
    run = cc.run_dir(f"calibration/{beads.name}", "continuum", cc.level_name(angle, "dem", closure))
    out = subprocess.run([sys.executable, str(REPO / "scripts/chute-profile.py"), str(run)],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    f = out[2].split()
    return {"alpha": float(f[1]), "theta": float(f[2]), "reported": float(f[8]), "solver": float(f[9])}


def test_the_consistent_g0prime_lets_the_reported_pressure_carry_the_layer(beads, chutes):
    """openfoam/src/pbCappedRadial: above alphaMinFriction v1912's SinclairJackson
    g0prime is not the derivative of its capped g0, so the solver's particle-pressure
    force holds the sheared layer while the kinetic plus frictional pressure that the
    closures see falls short of its weight; with the consistent g0prime the layer packs
    denser and the reported pressure holds it. At 26 deg after 1 s the base row is dense
    (alpha above alphaMinFriction 0.5) and agitated; its reported pressure is the weight to
    7% with the capped g0prime (the rest: the free surface, whose one-cell jump in alpha
    the force's face interpolation spreads) and at least 4% further short of it with
    v1912's (measured: 0.97 and 0.90; in the 8 s check at 26 deg 0.96 and 0.86), while the
    solver's integrated force is the weight in both."""
    rows = {}
    for closure in ("muITotalPressure", "muITotalPressureCappedG0"):
        rec = _run(chutes, 26.0, closure, time_s=1.0)
        assert rec.complete, rec.message
        rows[closure] = _base_row(beads, 26.0, closure)
    out = cc.run_dir(f"calibration/{beads.name}", "continuum", cc.level_name(26.0, "dem", "muITotalPressureCappedG0"))
    assert "SinclairJacksonCapped: g0prime = 0 above alphaMinFriction" in \
        (out / "case" / "log.twoPhaseEulerFoam").read_text()
    stock, capped = rows["muITotalPressure"], rows["muITotalPressureCappedG0"]
    assert all(r["alpha"] > 0.5 and r["theta"] > 0 for r in rows.values()), rows
    # the momentum balance: either way the solver's force holds the layer (to 10%: the layer
    # still settles at 1 s, and the script reads the force's face interpolation; measured
    # 1.03 to 1.07)
    assert all(abs(r["solver"] - 1) < 0.10 for r in rows.values()), rows
    assert abs(capped["reported"] - 1) < 0.07, rows
    assert stock["reported"] < capped["reported"] - 0.04, rows
