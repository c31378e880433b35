"""Pictures of the powder itself, for the report: a continuum case's solids fraction
(alpha.particles over the mesh) at its first, middle and last written time, and DEM
particles (coloured by speed) at a run's first, middle and last VTK frame, and for a
vibrated bed the continuum's alpha = 0.1 surface over the particles. The engines call these
(Engine.picture); they draw what a run left in its results folder, so an archived run,
which keeps only timeseries.csv and run.json, has no picture."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .reporting import pyplot


# ------------------------------------------------------------------------- continuum
def written_times(case: Path) -> list[Path]:
    """The case's time folders holding alpha.particles, in time order."""
    out = []
    for p in case.iterdir() if case.is_dir() else []:
        try:
            t = float(p.name)
        except ValueError:
            continue
        if (p / "alpha.particles").exists():
            out.append((t, p))
    return [p for _, p in sorted(out)]


def continuum_cells(time_dir: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x, y, alpha) of the cells in the picture's plane: every cell of a planar or wedge
    mesh, the layer nearest z = 0 of a 3D one. Reads the cell centres OpenFOAM's
    writeCellCentres left in the time folder (time_dir/C)."""
    from foamlib import FoamFieldFile
    centres = np.asarray(FoamFieldFile(time_dir / "C").internal_field, dtype=float)
    alpha = np.asarray(FoamFieldFile(time_dir / "alpha.particles").internal_field, dtype=float)
    if alpha.ndim == 0:                  # a uniform field
        alpha = np.full(len(centres), float(alpha))
    z = centres[:, 2]
    # a planar or wedge mesh is one cell deep (one z); of a 3D mesh keep the layer nearest z = 0
    z0 = z[np.argmin(np.abs(z))]
    layer = np.abs(z - z0) <= 1e-9 + 1e-6 * np.ptp(z)
    return centres[layer, 0], centres[layer, 1], alpha[layer]


# ------------------------------------------------------------------------------ DEM
def dem_frames(run_dir: Path) -> list[Path]:
    """The run's particle frames (dumps/particles_<step>.vtk), in step order."""
    frames = [p for p in (run_dir / "dumps").glob("particles_*.vtk") if "boundingBox" not in p.name]
    return sorted(frames, key=lambda p: int(p.stem.rsplit("_", 1)[-1]))


def read_vtk_frame(path: Path) -> dict[str, np.ndarray]:
    """Points and point fields of a LIGGGHTS ASCII `dump custom/vtk` frame: 'points'
    (n x 3) and each field by name (n x components)."""
    tokens = path.read_text().split()
    out: dict[str, np.ndarray] = {}
    i = tokens.index("POINTS")
    n = int(tokens[i + 1])
    out["points"] = np.asarray(tokens[i + 3:i + 3 + 3 * n], dtype=float).reshape(n, 3)
    if "FIELD" in tokens:
        j = tokens.index("FIELD")
        k = j + 3
        for _ in range(int(tokens[j + 2])):
            name, comps, count = tokens[k], int(tokens[k + 1]), int(tokens[k + 2])
            values = np.asarray(tokens[k + 4:k + 4 + comps * count], dtype=float)
            out[name] = values.reshape(count, comps)
            k += 4 + comps * count
    return out


# ---------------------------------------------------------------------------- figures
def _triangulation(x: np.ndarray, y: np.ndarray):
    """A triangulation of the cell centres that covers the mesh and nothing else: Delaunay
    triangles longer than twice the local cell size (the fourth-nearest centre of their
    corners: a cell's longer side on a structured grid of stretched cells) span a gap or a
    concave corner, and are masked."""
    from matplotlib.tri import Triangulation
    from scipy.spatial import cKDTree
    pts = np.column_stack([x, y])
    near, _ = cKDTree(pts).query(pts, k=min(5, len(pts)))
    local = near[:, -1]
    tri = Triangulation(x, y)
    corners = tri.triangles
    edges = np.stack([np.hypot(*(pts[corners[:, i]] - pts[corners[:, (i + 1) % 3]]).T)
                      for i in range(3)], axis=1)
    tri.set_mask(edges.max(axis=1) > 2.0 * local[corners].max(axis=1))
    return tri


def _marker_area(ax, size: float, extent: float) -> float:
    """Scatter marker area (points^2) that draws a length `size` at the axes' scale, the
    axes spanning `extent` (same unit)."""
    width_pt = ax.get_window_extent().width * 72.0 / ax.figure.dpi
    return max(0.5, (size / extent * width_pt) ** 2)


def picked_times(case: Path) -> list[Path]:
    """The first, middle and last written time of a case ([] with fewer than two)."""
    times = written_times(case)
    return [times[0], times[len(times) // 2], times[-1]] if len(times) >= 2 else []


def continuum_figure(case: Path, title: str, alpha_max: float, wedge: bool, out: Path) -> Path | None:
    """The solids fraction at picked_times(case), whose folders hold the cell centres C."""
    picks = picked_times(case)
    if not picks:
        return None
    plt, fig, axes = _panels(len(picks))
    image = None
    for ax, tdir in zip(axes, picks):
        x, y, a = continuum_cells(tdir)
        if wedge:                      # the axisymmetric funnel, mirrored about its axis
            x, y, a = np.concatenate([x, -x]), np.concatenate([y, y]), np.concatenate([a, a])
        x_mm, y_mm = 1e3 * x, 1e3 * y
        ax.set_aspect("equal")
        image = ax.tripcolor(_triangulation(x_mm, y_mm), a, shading="gouraud", cmap="viridis",
                             vmin=0.0, vmax=alpha_max)
        ax.set_title(f"t = {float(tdir.name):.4g} s")
    return _save(plt, fig, axes, image, "solids fraction alpha.particles", title, out)


def particles_figure(run_dir: Path, title: str, out: Path) -> Path | None:
    """DEM particles by speed at the run's first, middle and last VTK frame."""
    frames = dem_frames(run_dir)
    if len(frames) < 2:
        return None
    picks = [frames[0], frames[len(frames) // 2], frames[-1]]
    data = [read_vtk_frame(f) for f in picks]
    speeds = [np.linalg.norm(d["v"], axis=1) if "v" in d else np.zeros(len(d["points"])) for d in data]
    vmax = max(float(s.max()) if len(s) else 0.0 for s in speeds) or 1.0
    pts = 1e3 * np.concatenate([d["points"] for d in data])
    extent = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]), 1e-12)
    plt, fig, axes = _panels(len(picks))
    image = None
    for ax, d, s, f in zip(axes, data, speeds, picks):
        p = 1e3 * d["points"]
        ax.set_xlim(pts[:, 0].min(), pts[:, 0].max())
        ax.set_ylim(pts[:, 1].min(), pts[:, 1].max())
        ax.set_aspect("equal")
        diameter = 2e3 * float(np.median(d["radius"])) if "radius" in d and len(p) else extent / 100
        image = ax.scatter(p[:, 0], p[:, 1], c=s, s=_marker_area(ax, diameter, extent),
                           cmap="magma", vmin=0.0, vmax=vmax, linewidths=0)
        ax.set_title(f"step {f.stem.rsplit('_', 1)[-1]}: {len(p):,} particles")
    return _save(plt, fig, axes, image, "particle speed (m/s)", title, out)


def frame_time_s(frame: Path, step0: int, dt_s: float) -> float:
    """A DEM frame's simulated time: its step counted from the end of the fill."""
    return (int(frame.stem.rsplit("_", 1)[-1]) - step0) * dt_s


def surface_over_particles(case: Path, run_dir: Path, step0: int, dt_s: float, title: str,
                           out: Path, alpha: float = 0.1) -> Path | None:
    """The DEM particles at their run's first, middle and last frame, and over them the
    continuum's alpha = `alpha` surface at the written time nearest each frame: where the
    two engines put the top of a vibrated bed. The continuum's time folders must hold their
    cell centres C (ContinuumEngine.cell_centres)."""
    frames, times = dem_frames(run_dir), written_times(case)
    if len(frames) < 2 or len(times) < 2:
        return None
    picks = [frames[0], frames[len(frames) // 2], frames[-1]]
    plt, fig, axes = _panels(len(picks), height_in=3.0)
    extent = None
    for ax, f in zip(axes, picks):
        d = read_vtk_frame(f)
        p = 1e3 * d["points"]
        t = frame_time_s(f, step0, dt_s)
        tdir = min(times, key=lambda x: abs(float(x.name) - t))
        x, y, a = continuum_cells(tdir)
        x_mm, y_mm = 1e3 * x, 1e3 * y
        # a window on the bed's top: twice the height of the densest of the two beds,
        # twice that wide, about the box's middle
        if extent is None:
            top = max(np.percentile(p[:, 1], 99) if len(p) else 0.0,
                      y_mm[a > alpha].max() if (a > alpha).any() else 0.0)
            extent = 2.0 * max(top - y_mm.min(), 1e-12)
            middle = 0.5 * (x_mm.min() + x_mm.max())
            window = (max(x_mm.min(), middle - extent), min(x_mm.max(), middle + extent))
        ax.set_aspect("equal")
        ax.set_xlim(*window)
        ax.set_ylim(y_mm.min(), y_mm.min() + extent)
        diameter = 2e3 * float(np.median(d["radius"])) if "radius" in d and len(p) else extent / 100
        ax.scatter(p[:, 0], p[:, 1], s=_marker_area(ax, diameter, window[1] - window[0]), color="0.45",
                   linewidths=0, label="DEM particles")
        if a.min() < alpha < a.max():
            ax.tricontour(_triangulation(x_mm, y_mm), a, levels=[alpha], colors="tab:red",
                          linewidths=1.6)
        ax.plot([], [], color="tab:red", label=f"continuum alpha = {alpha:g}")
        ax.set_title(f"DEM t = {t:.3g} s, continuum t = {float(tdir.name):.3g} s", fontsize=9)
        ax.set_xlabel("x (mm)")
    axes[0].set_ylabel("y (mm)")
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def _panels(n: int, height_in: float = 4.6):
    plt = pyplot()
    fig, axes = plt.subplots(1, n, figsize=(3.7 * n, height_in), sharex=True, sharey=True)
    return plt, fig, list(axes)


def _save(plt, fig, axes, image, label: str, title: str, out: Path) -> Path:
    for ax in axes:
        ax.set_xlabel("x (mm)")
    axes[0].set_ylabel("y (mm)")
    fig.colorbar(image, ax=axes, label=label, shrink=0.85)
    fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
