"""The project solver's -P grad(Theta) term (openfoam/solver/twoPhaseEulerFoam/
granularTemperaturePressure.H) in real runs of the closed 20 x 40 mm box of wall_cases.py
(settled powder alpha 0.55 in the lower half, kineticTheory with Lun pressure), its floor
a pbVibratingWallParticleTheta wall at 37.1 Hz and 1.25 mm (the vibrated bed's top
frequency, paper 3.2.1):

  - with `thetaGradient on` the heated floor pushes the packed bed up: its centre of mass
    rises; with `off` the bed stays where the stock solver keeps it, because v1912 applies
    the particle pressure only as pPrime grad(alpha), and grad(alpha) = 0 inside a
    uniformly packed bed (why the vibrated bed did not depend on frequency before);
  - `thetaGradient off` is the stock solver bit for bit (fields equal to 1e-12 of a run
    without the dictionary);
  - a granularPressureModel other than Lun is refused before the first step.
Each run: 150 steps of 200 cells, about 1-2 s."""

from __future__ import annotations

import pytest

import foamutil as fu
import wall_cases as wc
from at_once import in_threads

pytestmark = [pytest.mark.solver]

N_STEPS = 150
FREQ, AMPLITUDE = 37.1, 1.25e-3   # Hz, m: vibrated bed (paper 3.2.1)
VIB_FLOOR = {"type": "pbVibratingWallParticleTheta", "restitutionCoefficient": 0.8,
             "specularityCoefficient": 0.25, "frequency": FREQ, "amplitude": AMPLITUDE}
FIELD_TOL = 1e-12


def run_box(root, name, theta_gradient: str | None, pressure_model: str = "Lun"):
    p = wc.BoxCase(n_steps=N_STEPS, write_interval=N_STEPS, write_precision=17,
                   theta_floor=dict(VIB_FLOOR))
    case = wc.write_box_case(root / name, p)
    if theta_gradient is not None:
        fu.write_dict(case / "constant/granularPressureGradient", "granularPressureGradient",
                      f"thetaGradient {theta_gradient};\nparticlePhase particles;\n")
    if pressure_model != "Lun":
        fu.edit_dict(case / "constant/turbulenceProperties.particles",
                     granularPressureModel=pressure_model)
    run = wc.run_solver(case, timeout=120, check=False)
    return case, p, run


def centre_of_mass_height(case_time, p) -> float:
    alpha = wc.internal_field(case_time / "alpha.particles", p.nx * p.ny)
    heights = [(j + 0.5) * p.dy for j in range(p.ny) for _ in range(p.nx)]
    return sum(a * h for a, h in zip(alpha, heights)) / sum(alpha)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("thetaP")
    flags = (("on", "on"), ("off", "off"), ("absent", None))
    done = in_threads([(run_box, (root, name, flag), {}) for name, flag in flags])
    return {name: run for (name, _), run in zip(flags, done)}


def test_heated_floor_lifts_the_bed_only_with_the_theta_term(runs):
    heights = {}
    for name in ("on", "off"):
        case, p, run = runs[name]
        assert run.returncode == 0, fu.tail(run.log)
        assert len(fu.time_steps(run.log)) == N_STEPS
        times = fu.time_dirs(case)
        heights[name] = (centre_of_mass_height(times[0], p), centre_of_mass_height(times[-1], p))
        print(f"thetaGradient {name}: centre of mass {1e3 * heights[name][0]:.3f} -> "
              f"{1e3 * heights[name][1]:.3f} mm")
    h0_on, h_on = heights["on"]
    h0_off, h_off = heights["off"]
    # on: the floor's P grad(Theta) (near-floor P Theta ~ kPa against a bed weight of
    # ~0.1 kPa) lifts the bed: at least a quarter cell (0.5 mm) in 0.03 s (measured 0.92 mm)
    assert h_on - h0_on > 0.25 * wc.BoxCase().dy, heights
    # off: no force reaches the packed interior; only the surface rows rearrange (measured
    # +0.05 mm): at most a fifth of the bound above
    assert h_off - h0_off < 0.05 * wc.BoxCase().dy, heights


def test_off_is_the_stock_solver(runs):
    (case, p, run), (case_a, _, run_a) = runs["off"], runs["absent"]
    assert run.returncode == 0 and run_a.returncode == 0
    assert "granularPressureGradient: adding" not in run.log
    n = p.nx * p.ny
    t, t_a = fu.time_dirs(case)[-1], fu.time_dirs(case_a)[-1]
    assert t.name == t_a.name
    for f in ("alpha.particles", "Theta.particles", "p"):
        a, b = wc.internal_field(t / f, n), wc.internal_field(t_a / f, n)
        worst = max(abs(x - y) / max(abs(x), abs(y), 1e-300) for x, y in zip(a, b))
        assert worst <= FIELD_TOL, (f, worst)


def test_on_is_announced(runs):
    assert "granularPressureGradient: adding -P grad(Theta) to particles" in runs["on"][2].log


def test_other_pressure_model_refused(tmp_path):
    case, p, run = run_box(tmp_path, "syamlal", "on", pressure_model="SyamlalRogersOBrien")
    assert run.returncode not in (0, None)
    assert fu.time_steps(run.log) == []
    assert "needs granularPressureModel Lun" in run.log, fu.tail(run.log)
