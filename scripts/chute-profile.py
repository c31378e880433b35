#!/usr/bin/env python3
"""Print the depth profile of a continuum calibration chute at its last written time:
solids fraction, granular temperature and velocity along the slope, row by row from
the base (the mesh's cells are in rows of continuum_chute.COLUMNS); and the normal
stress three ways:
- the weight of the layer above (rho_s g cos(theta) int alpha dz, what a steady uniform
  layer carries);
- the particle pressure as the model reports it: Lun et al. (1984) kinetic pressure
  p_k = rho_s alpha Theta (1 + 2 (1 + e) alpha g0), with the Sinclair-Jackson g0 as
  OpenFOAM v1912 computes it (alpha capped at alphaMinFriction), plus the
  Johnson-Jackson-Schaeffer frictional pressure p_f of the case's coefficients (the
  muITotalPressure closures take mu(I) on p_k + p_f, the engine's muI on p_f alone);
- the load the solver's momentum equation carries: its particle-pressure force
  pPrime d(alpha)/dz + P d(Theta)/dz (powderbench's Theta-gradient term) integrated from
  the top, with pPrime's g0prime as the case's radial model computes it (v1912's
  SinclairJackson: the uncapped derivative at the cap above alphaMinFriction;
  SinclairJacksonCapped: zero there).
In a steady layer the solver's load is the weight; where p_k + p_f is less, mu(I) on it
sees less than the load.

    .venv/bin/python scripts/chute-profile.py results/calibration/glass_beads_3mm/continuum/chute_26deg_e_effective

With the DEM's run of the same angle as a second argument, also the DEM's solids fraction
and velocity averaged over each continuum row's height above the rough base's top, and
the depth-averaged velocity of each over the layer (where the two differ: the density of
the flowing layer, a basal shear layer, the free surface):

    .venv/bin/python scripts/chute-profile.py RUN results/calibration/glass_beads_3mm/dem/chute_26deg
"""
import math
import sys
from pathlib import Path

import numpy as np
from foamlib import FoamCase

from powderbench.calibration.continuum_chute import COLUMNS
from powderbench.calibration.deck import BASE_DIAMETERS
from powderbench.calibration.particle_pressure import ParticlePressure
from powderbench.runs import RunRecord


def dem_rows(dem_run: Path, dz: float, n_rows: int) -> tuple[np.ndarray, np.ndarray]:
    """(phi, u) of the DEM's steady profile (calibration/measure.py, in run.json) averaged
    over rows of height dz from the top of its frozen base."""
    extra = RunRecord.read(dem_run).extra
    d = float(extra["dem"]["diameter_m"])
    z = np.asarray(extra["profile"]["z_m"]) - (BASE_DIAMETERS + 0.5) * d
    phi, u = np.asarray(extra["profile"]["phi"]), np.asarray(extra["profile"]["u_m_s"])
    row = np.floor(z / dz).astype(int)
    out_phi, out_u = np.zeros(n_rows), np.zeros(n_rows)
    for j in range(n_rows):
        m = (row == j) & (z >= 0)
        if m.any():
            out_phi[j] = phi[m].mean()
            out_u[j] = np.sum(phi[m] * u[m]) / max(np.sum(phi[m]), 1e-12)
    return out_phi, out_u


def main(run: Path, dem_run: Path | None = None) -> int:
    case = FoamCase(run / "case")
    last = case[-1]
    alpha = np.asarray(last["alpha.particles"].internal_field)
    theta = np.asarray(last["Theta.particles"].internal_field)
    u = np.asarray(last["U.particles"].internal_field)
    # the mesh keeps the normal part of gravity, 9.81 cos(theta) (calibration/continuum_chute.py):
    # read from the case, so that a run still going is profiled too
    angle = math.acos(min(1.0, float(np.linalg.norm(case.file("constant/g")["value"])) / 9.81))
    pp = ParticlePressure.of_case(case)
    rho = pp.rho_kg_m3
    dz = float(case.file("system/blockMeshDict")["vertices"][3][1]) / (len(alpha) // COLUMNS)
    rows = [slice(j * COLUMNS, (j + 1) * COLUMNS) for j in range(len(alpha) // COLUMNS)]
    a = np.array([alpha[s].mean() for s in rows])
    th = np.array([theta[s].mean() for s in rows])
    lun, p_f = pp.lun, pp.frictional

    # the solver's force face by face from the top, discretised as it is: cell values
    # interpolated linearly to the faces (on this uniform mesh, the mean of the two cells),
    # the Theta part faded by the more dilute cell (granularTemperaturePressure's guard)
    dense_alpha = float(case.file("constant/granularPressureGradient").get("alphaDense", 0.1))
    dense = np.clip((a - 0.5 * dense_alpha) / (0.5 * dense_alpha), 0.0, 1.0)
    p_prime = th * pp.lun_prime(a) + pp.frictional_prime(a)
    load = np.zeros(len(a))
    for j in range(len(a) - 2, -1, -1):
        face = slice(j, j + 2)
        load[j] = load[j + 1] + p_prime[face].mean() * (a[j] - a[j + 1]) \
            + dense[face].min() * lun(a[face]).mean() * (th[j] - th[j + 1])
    above = np.cumsum(a[::-1])[::-1] - 0.5 * a          # alpha integrated above each row centre, in cells
    # the inertial number on the weight, as the DEM's profile defines it: I = gamma d /
    # sqrt(P / rho_s), gamma by central differences of the row velocities
    d = float(case.file("constant/phaseProperties")["particles", "constantCoeffs", "d"])
    shear = np.gradient(np.array([u[s][:, 0].mean() for s in rows]), dz)
    weights = rho * 9.81 * math.cos(angle) * np.maximum(above, 1e-9) * dz
    inertial = np.abs(shear) * d / np.sqrt(weights / rho)
    print(f"{run}: t = {last.time:g} s; rows of {COLUMNS} cells from the base, {1e3 * dz:.3g} mm tall")
    print("row  alpha   Theta (m2/s2)  u (m/s)  weight above (Pa)  kinetic p (Pa)  kinetic / weight"
          "  frictional p (Pa)  (kinetic + frictional) / weight  solver's load / weight"
          "  I (weight)")
    for j, s in enumerate(rows):
        if a[j] <= 0.01:
            continue
        p_kin = lun(a[j]) * th[j]
        weight = rho * 9.81 * math.cos(angle) * above[j] * dz
        print(f"{j:3d}  {a[j]:.3f}  {th[j]:.3e}      {u[s][:, 0].mean():.3f}    {weight:8.1f}"
              f"           {p_kin:8.1f}        {p_kin / weight:.2f}"
              f"              {p_f(a[j]):8.1f}           {(p_kin + p_f(a[j])) / weight:.2f}"
              f"                          {load[j] / weight:.2f}"
              f"                   {inertial[j]:.3f}")
    if dem_run is not None:
        ux = np.array([u[s][:, 0].mean() for s in rows])
        phi_dem, u_dem = dem_rows(dem_run, dz, len(rows) + 10)
        print(f"\nthe DEM ({dem_run}) on the same rows above its base's top:")
        print("row  alpha (continuum)  phi (DEM)  u continuum (m/s)  u DEM (m/s)")
        for j in range(len(phi_dem)):
            if max(a[j] if j < len(a) else 0.0, phi_dem[j]) <= 0.01:
                continue
            cont = f"{a[j]:.3f}              " if j < len(a) else "–                  "
            cu = f"{ux[j]:.3f}              " if j < len(a) else "–                  "
            print(f"{j:3d}  {cont} {phi_dem[j]:.3f}      {cu} {u_dem[j]:.3f}")
        print(f"depth-averaged velocity (solids-weighted): continuum {np.sum(a * ux) / np.sum(a):.3f} m/s,"
              f" DEM {np.sum(phi_dem * u_dem) / np.sum(phi_dem):.3f} m/s; held solids (rows x fraction):"
              f" continuum {np.sum(a):.2f}, DEM {np.sum(phi_dem):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2]) if len(sys.argv) > 2 else None))
