"""What a calibration test measured, from its mean-velocity series and particle frames.

- status: 'arrested' (the layer's mean speed over the steady window below
  ARREST_SPEED_FRACTION x sqrt(g d)), 'steady' (its linear trend over the window changes
  the mean speed by less than STEADY_CHANGE), else 'accelerating';
- the depth profile over the steady window (bins of BIN_DIAMETERS): solids fraction
  phi(z), velocity u(z), pressure P(z) = rho_s g cos(theta) int_z phi dz' (the weight of
  the layer above: uniform steady flow), shear rate du/dz, and the inertial number
  I(z) = (du/dz) d / sqrt(P / rho_s) (GDR MiDi 2004), averaged over the layer's interior
  (EDGE_DIAMETERS clear of the base and of the free surface);
- the depth-averaged velocity u_bar, the layer thickness h = int phi dz / phi_bulk and
  the hold-up m_A = rho_s int phi dz, which the continuum's chute is compared on.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd

G = 9.81
ARREST_SPEED_FRACTION = 0.01
STEADY_CHANGE = 0.05
BIN_DIAMETERS = 0.5
EDGE_DIAMETERS = 3.0


_THERMO = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")


def thermo_rows(paths: list[Path]) -> pd.DataFrame:
    """The tilted phase's thermo rows (step, atoms, u, ke, cpu) of every segment, a step
    written twice (a resumed segment repeats its restart's step) kept once, the last."""
    rows = {}
    for path in paths:
        for line in path.read_text(errors="replace").splitlines():
            m = _THERMO.match(line)
            if m:
                try:
                    rows[int(m[1])] = (int(m[2]), float(m[3]), float(m[4]), float(m[5]))
                except ValueError:
                    continue
    return pd.DataFrame([(s, *v) for s, v in sorted(rows.items())],
                        columns=["step", "atoms", "u", "ke", "cpu"])


def status(t_s: np.ndarray, u_m_s: np.ndarray, window_s: float, diameter_m: float) -> tuple[str, float, float]:
    """(status, mean speed over the window in m/s, relative change over it by its trend)."""
    t_s, u_m_s = np.asarray(t_s, float), np.asarray(u_m_s, float)
    w = t_s >= t_s[-1] - window_s
    mean = float(np.mean(u_m_s[w]))
    if abs(mean) < ARREST_SPEED_FRACTION * math.sqrt(G * diameter_m):
        return "arrested", mean, math.nan
    slope = float(np.polyfit(t_s[w], u_m_s[w], 1)[0])
    change = slope * window_s / mean
    return ("steady" if abs(change) < STEADY_CHANGE else "accelerating"), mean, change


def read_frame(path: Path) -> np.ndarray:
    """(z, vx, radius) of each particle of a LIGGGHTS custom dump 'id z vx radius'."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    data = np.loadtxt(lines[start:], ndmin=2)
    return data[:, 1:4] if data.size else np.zeros((0, 3))


def profile(frames: list[np.ndarray], area_m2: float, diameter_m: float, density_kg_m3: float,
            angle_deg: float, base_top_m: float) -> dict:
    """The steady layer's depth profile and the measures it gives (module docstring)."""
    d = diameter_m
    dz = BIN_DIAMETERS * d
    top = max(float(f[:, 0].max()) for f in frames if len(f)) + d
    edges = np.arange(0.0, top + dz, dz)
    centres = 0.5 * (edges[1:] + edges[:-1])
    vol = np.zeros(len(centres))
    mom = np.zeros(len(centres))
    count = np.zeros(len(centres))
    for f in frames:
        idx = np.clip(np.digitize(f[:, 0], edges) - 1, 0, len(centres) - 1)
        v = 4 / 3 * math.pi * f[:, 2] ** 3
        np.add.at(vol, idx, v)
        np.add.at(mom, idx, v * f[:, 1])
        np.add.at(count, idx, 1)
    phi = vol / (len(frames) * area_m2 * dz)
    u = np.divide(mom, vol, out=np.zeros_like(mom), where=vol > 0)
    above = base_top_m <= centres
    held = float(np.sum(phi[above]) * dz)
    bulk = float(np.median(phi[above][phi[above] > 0.2])) if np.any(phi[above] > 0.2) else float(phi.max())
    surface = float(centres[above & (phi >= 0.5 * bulk)].max()) if np.any(above & (phi >= 0.5 * bulk)) else base_top_m
    cos = math.cos(math.radians(angle_deg))
    pressure = density_kg_m3 * G * cos * np.cumsum((phi * dz)[::-1])[::-1]
    shear = np.gradient(u, dz)
    inner = (centres > base_top_m + EDGE_DIAMETERS * d) & (centres < surface - EDGE_DIAMETERS * d)
    inertial = np.where(pressure > 0, shear * d / np.sqrt(np.maximum(pressure, 1e-30) / density_kg_m3), np.nan)
    values = inertial[inner]
    h = held / bulk if bulk > 0 else math.nan
    return {
        "z_m": centres.tolist(), "phi": phi.tolist(), "u_m_s": u.tolist(),
        "inertial_number": float(np.mean(values)) if values.size else math.nan,
        "inertial_number_sd": float(np.std(values, ddof=1)) if values.size > 1 else math.nan,
        "interior_bins": int(values.size),
        "phi_bulk": bulk, "surface_m": surface, "layer_thickness_m": h,
        "holdup_kg_m2": density_kg_m3 * held,
        "layer_diameters": h / d if math.isfinite(h) else math.nan,
    }


def test_measures(t_s, u_m_s, frames: list[np.ndarray], window_s: float, area_m2: float,
                  diameter_m: float, density_kg_m3: float, angle_deg: float,
                  base_top_m: float) -> tuple[dict, dict]:
    """(the test's measures, its depth profile z_m / phi / u_m_s) over the last window_s."""
    kind, speed, change = status(t_s, u_m_s, window_s, diameter_m)
    found = {"status": kind, "mean_velocity_m_s": speed, "relative_change_over_window": change,
             "window_s": window_s, "frames": len(frames)}
    if not frames:
        return found, {}
    prof = profile(frames, area_m2, diameter_m, density_kg_m3, angle_deg, base_top_m)
    found.update({k: v for k, v in prof.items() if k not in ("z_m", "phi", "u_m_s")})
    return found, {k: prof[k] for k in ("z_m", "phi", "u_m_s")}
