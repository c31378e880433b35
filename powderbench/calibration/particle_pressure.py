"""The particle-pressure terms of OpenFOAM v1912's kinetic theory, in numpy, read from a
case's kineticTheoryCoeffs: for the diagnostic scripts (scripts/chute-profile.py,
scripts/hopper-pprime.py) that compare what the solver's momentum equation carries
(pPrime grad(alpha)) with the pressure the frictional closure multiplies.

- Sinclair-Jackson g0 with alpha capped at alphaMinFriction (SinclairJacksonRadial::g0),
  and its g0prime as v1912 has it (above the cap held at its value at the cap, though g0 is
  constant there) or as SinclairJacksonCapped has it (zero above the cap: the derivative
  of the capped g0);
- Lun et al. (1984) pressure coefficient P (p_k = P Theta) and LunPressure's pPrime part;
- the Johnson-Jackson-Schaeffer frictional pressure and its derivative (the engine's muI
  and the calibration's muITotalPressure take both from it).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ParticlePressure:
    rho_kg_m3: float
    e: float
    alpha_max: float
    alpha_min_friction: float
    fr_Pa: float
    eta: float
    p_exp: float
    alpha_delta_min: float
    capped: bool            # SinclairJacksonCapped: g0prime zero above alphaMinFriction

    @classmethod
    def of_case(cls, case) -> "ParticlePressure":
        """From a foamlib FoamCase's turbulenceProperties.particles and the solid density."""
        kt = case.file("constant/turbulenceProperties.particles")["RAS", "kineticTheoryCoeffs"]
        # muITotalPressure reads the engine's muICoeffs (calibration/continuum_chute.py)
        name = str(kt["frictionalStressModel"])
        fr = kt["muICoeffs" if name.startswith("muI") else f"{name}Coeffs"]
        rho = case.file("constant/thermophysicalProperties.particles")["mixture", "equationOfState", "rho"]
        return cls(float(rho), float(kt["e"]), float(kt["alphaMax"]), float(kt["alphaMinFriction"]),
                   float(fr["Fr"]), float(fr["eta"]), float(fr["p"]), float(fr["alphaDeltaMin"]),
                   str(kt["radialModel"]) == "SinclairJacksonCapped")

    def g0(self, a):
        return 1.0 / (1.0 - np.cbrt(np.minimum(a, self.alpha_min_friction) / self.alpha_max))

    def g0prime(self, a, capped: bool | None = None):
        capped = self.capped if capped is None else capped
        b = np.cbrt(np.minimum(np.maximum(a, 1e-3), self.alpha_min_friction) / self.alpha_max)
        slope = (1.0 / (3 * self.alpha_max)) / (b - b * b) ** 2
        return slope * (np.asarray(a) <= self.alpha_min_friction) if capped else slope

    def lun(self, a):
        """P of Lun's kinetic pressure p_k = P Theta."""
        return self.rho_kg_m3 * a * (1 + 2 * (1 + self.e) * a * self.g0(a))

    def lun_prime(self, a, capped: bool | None = None):
        """LunPressure::granularPressureCoeffPrime (pPrime's part per unit Theta)."""
        return self.rho_kg_m3 * (1 + a * (1 + self.e) * (4 * self.g0(a) + 2 * self.g0prime(a, capped) * a))

    def frictional(self, a):
        a = np.asarray(a, float)
        over = np.maximum(a - self.alpha_min_friction, 0.0)
        return self.fr_Pa * over ** self.eta / np.maximum(self.alpha_max - a, self.alpha_delta_min) ** self.p_exp

    def frictional_prime(self, a):
        a = np.asarray(a, float)
        over = np.maximum(a - self.alpha_min_friction, 0.0)
        return self.fr_Pa * (self.eta * over ** (self.eta - 1) * (self.alpha_max - a)
                             + self.p_exp * over ** self.eta) \
            / np.maximum(self.alpha_max - a, self.alpha_delta_min) ** (self.p_exp + 1)
