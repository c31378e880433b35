#!/usr/bin/env python3
"""How much of a continuum hopper's particle-pressure force is v1912's g0prime at the cap.

OpenFOAM v1912's SinclairJackson radial model caps alpha at alphaMinFriction, so g0 is
constant above it, but its g0prime stays at the value it has at the cap instead of zero;
above the cap the pPrime that the momentum equation multiplies by
grad(alpha) carries 2 (1 + e) g0' alpha^2 rho_s Theta that no reported pressure holds
(README, "One powder in both engines"; the chutes measured it). This prints, for the
cells of a written time above alphaMinFriction (the region the frictional closure acts
in), volume-weighted: the share of the solids there, pPrime as the case computes it against pPrime with the capped
g0prime (calibration/particle_pressure.py), and the kinetic against the frictional
pressure. A share near zero says the hopper's rate does not depend on the fix; a large
share says the hopper has the chute's over-speed mechanism too.

    .venv/bin/python scripts/hopper-pprime.py results/conical_hopper/continuum/standard/simulated_time_s_1 [TIME]

TIME is a written time of the case (default: the middle one).
"""
import sys
from pathlib import Path

import numpy as np
from foamlib import FoamCase, FoamFieldFile

from powderbench.calibration.particle_pressure import ParticlePressure
from powderbench.continuum.foam import run_utility


def cell_volumes(case: Path) -> np.ndarray:
    """The mesh's cell volumes (writeCellVolumes into 0/, its field and log removed after:
    the run's folder is left as it was)."""
    run_utility(["postProcess", "-func", "writeCellVolumes", "-time", "0"], case, "hopperPprimeVolumes")
    try:
        return np.asarray(FoamFieldFile(case / "0/V").internal_field, float)
    finally:
        (case / "0/V").unlink(missing_ok=True)
        (case / "log.hopperPprimeVolumes").unlink(missing_ok=True)


def main(run: Path, time: str | None = None) -> int:
    case = FoamCase(run / "case")
    step = case[time] if time is not None else case[len(case) // 2]
    alpha = np.asarray(step["alpha.particles"].internal_field, float)
    theta = np.asarray(step["Theta.particles"].internal_field, float)
    volume = cell_volumes(run / "case")
    pp = ParticlePressure.of_case(case)
    solids = alpha * volume
    print(f"{run}: t = {step.time:g} s; the solids by the alpha of their cell:")
    edges = sorted({0.0, 0.3, 0.4, 0.45, pp.alpha_min_friction, 0.55, 1.0})
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (alpha > lo) & (alpha <= hi) if lo > 0 else (alpha > 0.01) & (alpha <= hi)
        print(f"  {lo:.2f} < alpha <= {hi:.2f}: {solids[inside].sum() / solids[alpha > 0.01].sum():6.1%}")
    dense = alpha > pp.alpha_min_friction
    if not dense.any():
        print(f"{run}: t = {step.time:g} s: no cell above alphaMinFriction {pp.alpha_min_friction:g}")
        return 1
    a, th, w = alpha[dense], theta[dense], volume[dense]
    as_run = th * pp.lun_prime(a) + pp.frictional_prime(a)
    capped = th * pp.lun_prime(a, capped=True) + pp.frictional_prime(a)
    p_kin, p_fr = pp.lun(a) * th, pp.frictional(a)

    def mean(x):
        return float(np.sum(w * x) / np.sum(w))

    radial = "SinclairJacksonCapped" if pp.capped else "SinclairJackson (v1912)"
    print(f"{run}: t = {step.time:g} s, {int(dense.sum())} of {alpha.size} cells above alphaMinFriction "
          f"{pp.alpha_min_friction:g} (volume-weighted over them); radial model {radial}")
    print(f"  mean alpha {mean(a):.3f}, mean Theta {mean(th):.3e} m2/s2")
    print(f"  pPrime as run / with the capped g0prime: {mean(as_run) / mean(capped):.3f} "
          f"(cell median {float(np.median(as_run / capped)):.3f})")
    print(f"  share of pPrime that is the uncapped g0prime term: {1 - mean(capped) / mean(as_run):.1%}")
    print(f"  kinetic pressure {mean(p_kin):.1f} Pa, frictional {mean(p_fr):.1f} Pa "
          f"(kinetic / frictional {mean(p_kin) / max(mean(p_fr), 1e-30):.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else None))
