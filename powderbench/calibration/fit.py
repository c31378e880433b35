"""Fits of the calibration tests: the mu(I) law from the steady chute flows, the wall
friction angle from the flat-wall tests.

mu(I) (Jop, Forterre & Pouliquen 2006): mu = mu_s + (mu_2 - mu_s) / (1 + I0 / I). In a
steady uniform layer mu = tan(theta) exactly, while I is measured with scatter, so the
law is fitted in its inverse form I(mu) = I0 (mu - mu_s) / (mu_2 - mu), weighted by each
angle's spread of I over the layer (scipy.optimize.curve_fit, absolute_sigma): the
standard errors are the square roots of the covariance's diagonal. Three points fit
three parameters exactly and test nothing, so at least MIN_POINTS are required.

The wall friction angle lies between the steepest flat-wall angle at which the layer
stays at rest and the shallowest at which it slides: the midpoint, +- half the bracket.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

MIN_POINTS = 4


class FitRefused(ValueError):
    pass


def mu_of_I(I, mu_s: float, mu_2: float, I0: float):
    I = np.asarray(I, float)
    return mu_s + (mu_2 - mu_s) / (1.0 + I0 / I)


def I_of_mu(mu, mu_s: float, mu_2: float, I0: float):
    mu = np.asarray(mu, float)
    return I0 * (mu - mu_s) / (mu_2 - mu)


@dataclass(frozen=True)
class MuIFit:
    mu_s: float
    mu_2: float
    I0: float
    mu_s_se: float
    mu_2_se: float
    I0_se: float
    points: int
    chi2_per_dof: float

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def fit_mu_I(mu: list[float], I: list[float], I_sd: list[float]) -> MuIFit:
    mu, I, sd = (np.asarray(x, float) for x in (mu, I, I_sd))
    ok = np.isfinite(mu) & np.isfinite(I) & (I > 0) & np.isfinite(sd) & (sd > 0)
    mu, I, sd = mu[ok], I[ok], sd[ok]
    if len(mu) < MIN_POINTS:
        raise FitRefused(f"mu(I) fit: {len(mu)} steady flows with a measured I; needs at least "
                         f"{MIN_POINTS} (three fit its three parameters exactly and test nothing)")
    lo, hi = float(mu.min()), float(mu.max())
    p0 = (0.9 * lo, hi + 0.5 * (hi - lo) + 0.05, 0.3)
    bounds = ([0.0, hi + 1e-6, 1e-6], [lo - 1e-6, 5.0, 10.0])
    p, cov = curve_fit(I_of_mu, mu, I, p0=p0, sigma=sd, absolute_sigma=True, bounds=bounds,
                       maxfev=20000)
    se = np.sqrt(np.diag(cov))
    chi2 = float(np.sum(((I - I_of_mu(mu, *p)) / sd) ** 2))
    dof = max(1, len(mu) - 3)
    return MuIFit(*(float(x) for x in p), *(float(x) for x in se), int(len(mu)), chi2 / dof)


@dataclass(frozen=True)
class WallFriction:
    angle_deg: float          # NaN where the tests do not bracket it
    half_bracket_deg: float
    at_rest_deg: float | None     # steepest angle at rest
    sliding_deg: float | None     # shallowest angle sliding
    consistent: bool          # no sliding angle below an angle at rest

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def wall_friction(angles_deg: list[float], at_rest: list[bool]) -> WallFriction:
    rest = [a for a, r in zip(angles_deg, at_rest) if r]
    slide = [a for a, r in zip(angles_deg, at_rest) if not r]
    lo, hi = (max(rest) if rest else None), (min(slide) if slide else None)
    consistent = lo is None or hi is None or lo < hi
    if lo is None or hi is None or not consistent:
        return WallFriction(math.nan, math.nan, lo, hi, consistent)
    return WallFriction(0.5 * (lo + hi), 0.5 * (hi - lo), lo, hi, True)
