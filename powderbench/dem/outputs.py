"""Readers of what LIGGGHTS wrote: the print files (ts.<seg>.txt), the screen's PB_ lines,
thermo tables, dumps; and the measures made from them with the shared definitions
(runs/measures.py): bed height, the settled fill's bulk density, the steady discharge
rate."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd

from ..runs.measures import bed_height_m, bed_slice_thickness_m, slice_profile
from ..scenes.geometry import ConicalFunnel, SlotHopper, VibratedBox, WavyDuct
from ..geometry.outline import wavy_duct_heights_m

#: the version of what these readers make of a run's LIGGGHTS output (timeseries.csv, the
#: particle balance): part of a run's currency (runs/manifest.py); raise it with any change
#: that alters what they read out of the same solver output
READER_VERSION = 1
_PB = re.compile(r"^(PB_[A-Z]+)\s+(.*)$")
_KV = re.compile(r"(\w+)=(\S+)")


def pb_lines(text: str) -> list[tuple[str, dict]]:
    """('PB_SETTLED', {'step': '123', ...}) for every machine-readable line."""
    out = []
    for line in text.splitlines():
        m = _PB.match(line.strip())
        if m:
            out.append((m.group(1), dict(_KV.findall(m.group(2)))))
    return out


def error_lines(text: str) -> list[str]:
    """LIGGGHTS ERROR lines, verbatim with their indented continuation lines (some errors
    list possible causes below), without repeats (every rank may print them)."""
    seen, out = set(), []
    lines = text.splitlines()
    for i, line in enumerate(lines):
        s = line.strip()
        if not s.startswith("ERROR"):
            continue
        parts = [s]
        for nxt in lines[i + 1:i + 8]:
            if not nxt.startswith((" ", "\t")) or not nxt.strip():
                break
            parts.append(nxt.strip())
        msg = " ".join(parts)
        if msg not in seen:
            seen.add(msg)
            out.append(msg)
    return out


def engine_version(text: str) -> str | None:
    m = re.search(r"LIGGGHTS \(Version ([^,)]+)", text)
    return m.group(1).strip() if m else None


def read_print_file(path: Path) -> pd.DataFrame:
    cols = ["step", "t_s", "atoms", "n_domain", "n_out", "n_passed"]
    if not path.exists() or path.stat().st_size == 0:
        return pd.DataFrame(columns=cols)
    rows = []
    for line in path.read_text().splitlines():
        parts = line.split()
        if len(parts) != len(cols) or not parts[0].isdigit():
            continue
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            continue
    frame = pd.DataFrame(rows, columns=cols)
    for c in ("step", "atoms", "n_domain", "n_out", "n_passed"):
        frame[c] = frame[c].round().astype("int64")
    return frame


def merge_segments(frames: list[tuple[int, pd.DataFrame]]) -> pd.DataFrame:
    """Segments in order of their start step: rows a later segment recomputed (after its
    restart step) replace the earlier segment's."""
    frames = sorted(frames, key=lambda sf: sf[0])
    kept = []
    for i, (start, frame) in enumerate(frames):
        end = frames[i + 1][0] if i + 1 < len(frames) else math.inf
        kept.append(frame[(frame["step"] > start) & (frame["step"] <= end)])
    merged = pd.concat(kept, ignore_index=True) if kept else pd.DataFrame()
    return merged.drop_duplicates("step", keep="last").sort_values("step").reset_index(drop=True)


def thermo_particle_steps(text: str) -> float:
    """Sum of atoms x steps over the thermo tables of a log (Step and Atoms columns)."""
    total = 0.0
    for block in re.split(r"(?:^|\n)[ \t]*Step\s+Atoms", text)[1:]:
        prev = None
        for line in block.splitlines()[1:]:
            parts = line.split()
            if len(parts) < 2 or not parts[0].isdigit() or not parts[1].isdigit():
                if prev is not None and line.startswith("Loop time"):
                    break
                continue
            step, atoms = int(parts[0]), int(parts[1])
            if prev is not None and step > prev[0]:
                total += (step - prev[0]) * 0.5 * (atoms + prev[1])
            prev = (step, atoms)
    return total


def read_dump_snapshots(path: Path, column: str = "y") -> dict[int, np.ndarray]:
    """{step: values of one column} from a LAMMPS custom dump with several snapshots."""
    out: dict[int, np.ndarray] = {}
    if not path.exists():
        return out
    text = path.read_text()
    for block in text.split("ITEM: TIMESTEP")[1:]:
        lines = block.strip().split("\n")
        try:
            step = int(lines[0])
            n = int(lines[2])
            header = lines[7].split()[2:]
            idx = header.index(column)
            vals = np.array([float(l.split()[idx]) for l in lines[8:8 + n]])
        except (ValueError, IndexError):
            continue  # a snapshot cut short by an interruption
        if len(vals) == n:
            out[step] = vals
    return out


def read_dump_table(path: Path) -> pd.DataFrame:
    text = path.read_text()
    block = text.split("ITEM: TIMESTEP")[-1].strip().split("\n")
    n = int(block[2])
    header = block[7].split()[2:]
    data = [list(map(float, l.split())) for l in block[8:8 + n]]
    return pd.DataFrame(data, columns=header)


def max_overlap_diameters(table: pd.DataFrame) -> float:
    """Largest particle-particle overlap (r_i + r_j - |x_i - x_j|) over the mean diameter
    in a dump with x, y, z, radius (periodic images are not paired: a slab's seam can
    only hide an overlap, never invent one)."""
    if len(table) < 2:
        return 0.0
    from scipy.spatial import cKDTree
    xyz = table[["x", "y", "z"]].to_numpy()
    r = table["radius"].to_numpy()
    pairs = cKDTree(xyz).query_pairs(2 * float(r.max()), output_type="ndarray")
    if len(pairs) == 0:
        return 0.0
    gap = np.linalg.norm(xyz[pairs[:, 0]] - xyz[pairs[:, 1]], axis=1)
    overlap = r[pairs[:, 0]] + r[pairs[:, 1]] - gap
    return max(0.0, float(overlap.max()) / (2 * float(r.mean())))


# ----------------------------------------------------------------------- bed height
def bed_height_series(snapshots: dict[int, np.ndarray], steps: list[int], particle_volume_m3: float,
                      slice_m: float, area_m2: float, top_m: float) -> list[float]:
    """Bed height (solids fraction crossing 0.1, runs/measures.py) at each step."""
    out = []
    for s in steps:
        y = snapshots.get(int(s))
        if y is None:
            out.append(math.nan)
            continue
        centres, frac = slice_profile(y, np.full_like(y, particle_volume_m3), slice_m,
                                      area_m2 * slice_m, top_m)
        out.append(bed_height_m(centres, frac))
    return out


def bed_slice_m(cell_size_m: float, diameter_m: float) -> float:
    return bed_slice_thickness_m(cell_size_m, diameter_m)


# ----------------------------------------------------------------- bulk density
def settled_core_fraction(table: pd.DataFrame, geometry, diameter_m: float,
                          plan_depth_m: float | None = None,
                          box_width_m: float | None = None) -> dict:
    """Mean solids fraction of the settled fill's core: horizontal slices 2 d thick,
    counting particle centres that lie at least 2 d from every wall, between 2 d above
    the fill's bottom and 2 d below its surface (the bed height of the same profile).
    A fill too small for that core is measured 1 d, then d/2 from the walls (stated in
    the result)."""
    for margin in (2.0, 1.0, 0.5):
        out = _core_fraction(table, geometry, diameter_m, plan_depth_m, box_width_m, margin)
        if out["slices"] > 0 and math.isfinite(out["solids_fraction"]):
            break
    out["wall_margin_diameters"] = margin
    return out


def _core_fraction(table, geometry, diameter_m, plan_depth_m, box_width_m, margin) -> dict:
    d = diameter_m
    x, y, z = table["x"].to_numpy(), table["y"].to_numpy(), table["z"].to_numpy()
    vol = math.pi / 6 * table["radius"].to_numpy() ** 3 * 8
    slab = 2 * d
    m = margin * d
    if isinstance(geometry, ConicalFunnel):
        y0 = geometry.outlet_height_m() + geometry.orifice_length_m
        tan_a = math.tan(math.radians(geometry.cone_half_angle_deg))
        cos_a = math.cos(math.radians(geometry.cone_half_angle_deg))

        def core(yc):
            return max(0.0, geometry.orifice_radius_m + (yc - y0) * tan_a - m / cos_a)

        inside = lambda yc: np.hypot(x, z) < core(yc)  # noqa: E731
        area = lambda yc: math.pi * core(yc) ** 2  # noqa: E731
        bottom = y0
    elif isinstance(geometry, SlotHopper):
        y0 = geometry.outlet_height_m() + geometry.slot_length_m
        tan_a = math.tan(math.radians(geometry.wall_angle_deg))
        cos_a = math.cos(math.radians(geometry.wall_angle_deg))

        def core(yc):
            return max(0.0, geometry.slot_width_m / 2 + (yc - y0) * tan_a - m / cos_a)

        inside = lambda yc: np.abs(x) < core(yc)  # noqa: E731
        area = lambda yc: 2 * core(yc) * plan_depth_m  # noqa: E731
        bottom = y0
    elif isinstance(geometry, VibratedBox):
        half = box_width_m / 2 - m
        inside = lambda yc: np.abs(x) < half  # noqa: E731
        area = lambda yc: 2 * half * plan_depth_m  # noqa: E731
        bottom = 0.0
    elif isinstance(geometry, WavyDuct):
        _, y_duct, _, _ = wavy_duct_heights_m(geometry)
        half = geometry.hopper_width_m / 2 - m
        inside = lambda yc: (np.abs(x) < half) & (np.abs(z) < half)  # noqa: E731
        area = lambda yc: (2 * half) ** 2  # noqa: E731
        bottom = y_duct
    else:
        raise NotImplementedError(geometry.kind)
    top = float(y.max()) + d
    edges = np.arange(bottom, top + slab, slab)
    centres, fracs = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        yc = 0.5 * (lo + hi)
        a = area(yc)
        if a <= 0:
            continue
        sel = inside(yc) & (y >= lo) & (y < hi)
        centres.append(yc)
        fracs.append(vol[sel].sum() / (a * slab))
    centres, fracs = np.array(centres), np.array(fracs)
    surface = bed_height_m(centres, fracs) if len(centres) else bottom
    ok = (centres > bottom + 2 * d + slab / 2) & (centres < surface - 2 * d - slab / 2)
    if not ok.any():  # a fill too shallow for a core: use every slice below the surface
        ok = centres < surface
    phi = float(np.mean(fracs[ok])) if ok.any() else math.nan
    return {"solids_fraction": phi, "fill_surface_m": float(surface),
            "slices": int(ok.sum()),
            "rule": " ".join(settled_core_fraction.__doc__.split("\n\n")[0].split())}


# ----------------------------------------------------------------- discharge rate
def steady_rate(frame: pd.DataFrame, initial_kg: float, lo: float = 0.2, hi: float = 0.7) -> dict:
    """Least-squares slope of mass_out(t) while between `lo` and `hi` of the initial mass
    has left (the start-up transient and the final emptying are left out)."""
    t = frame["t_s"].to_numpy()
    out = frame["mass_out_kg"].to_numpy()
    sel = (out >= lo * initial_kg) & (out <= hi * initial_kg)
    if sel.sum() < 3:
        return {"rate_kg_s": math.nan, "window": [lo, hi], "points": int(sel.sum())}
    slope, intercept = np.polyfit(t[sel], out[sel], 1)
    return {"rate_kg_s": float(slope), "window": [lo, hi], "points": int(sel.sum()),
            "t_window_s": [float(t[sel][0]), float(t[sel][-1])]}
