"""Reading a finished (or interrupted) case: function-object tables -> standard outputs.

Only this module knows where twoPhaseEulerFoam's function objects write; the comparison
layer reads the timeseries.csv made from them, never these files.
"""
from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..runs.measures import bed_height_m

MAX_TIMESERIES_ROWS = 400
#: the version of what these readers make of a case's output (timeseries.csv, the bounds,
#: the mass balance): part of a run's currency (runs/manifest.py); raise it with any change
#: that alters what they read out of the same solver output
READER_VERSION = 1


def time_folders(root: Path) -> list[Path]:
    """The sub-folders of `root` named by a time, in time order: a case's written times,
    or postProcessing/<function>/<start time>/, one per (re)start."""
    if not root.exists():
        return []
    return sorted((p for p in root.iterdir() if p.is_dir() and _is_number(p.name)),
                  key=lambda p: float(p.name))


def latest_time(root: Path) -> float:
    """The latest written time of a case folder (or processor0/), 0 when none is written."""
    folders = time_folders(root)
    return float(folders[-1].name) if folders else 0.0


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def read_table(case: Path, function: str, file: str) -> pd.DataFrame:
    """All restarts' tables of one function object, in time order, later runs winning: a
    segment's rows at or after the next segment's start are dropped (a run killed after
    its last written time had computed past the time its restart begins from)."""
    frames = []
    segments = time_folders(case / "postProcessing" / function)
    for i, start in enumerate(segments):
        path = start / file
        if not path.exists():
            continue
        rows = [line.replace("(", " ").replace(")", " ").split()
                for line in path.read_text().splitlines() if line.strip() and not line.startswith("#")]
        if rows:
            frame = pd.DataFrame(rows).apply(pd.to_numeric, errors="coerce").rename(columns={0: "t"})
            if i + 1 < len(segments):
                frame = frame[frame.t < float(segments[i + 1].name)]
            frames.append(frame)
    if not frames:
        return pd.DataFrame(columns=["t", 1])
    table = pd.concat(frames).drop_duplicates(subset="t", keep="last").sort_values("t")
    return table.reset_index(drop=True)


def discard_from(case: Path, restart_s: float) -> None:
    """Before a restart from `restart_s`: remove the function-object folders that start at
    or after it. The restart writes its own postProcessing/<function>/<restart_s>/, and
    OpenFOAM, finding that folder's file already there, would write to a renamed file
    (e.g. volFieldValue_0.dat) that the readers above never open: the restart's rows were
    lost and a resumed run read only the killed run's partial table (session 3)."""
    root = case / "postProcessing"
    for function in (root.iterdir() if root.exists() else []):
        for start in time_folders(function):
            if float(start.name) >= restart_s - 1e-12:
                shutil.rmtree(start)


@dataclass
class Balance:
    frame: pd.DataFrame           # t_s, mass_in_domain_kg, mass_out_kg at every step
    initial_mass_kg: float
    out_elsewhere_kg: np.ndarray  # cumulative mass through open patches other than the discharge

    @property
    def error(self) -> float:
        """|m_domain + m_out - m0| / m0 at the last step, all open patches counted."""
        if self.frame.empty:
            return math.nan
        last = self.frame.iloc[-1]
        total_out = last.mass_out_kg + self.out_elsewhere_kg[-1]
        return abs(last.mass_in_domain_kg + total_out - self.initial_mass_kg) / self.initial_mass_kg


def mass_balance(case: Path, rho_s: float, volume_factor: float, open_patches: list[str],
                 initial_mass_kg: float) -> Balance:
    """Mass in the domain (Eq 24, rho_s * integral of alpha) and the time integral of the
    solids mass flux through every open patch, step by step.

    mass_out_kg is what left through the discharge opening (outlet_plane, or every open
    patch where a scene has none); what leaves elsewhere (e.g. blown out of a hopper's
    top) is kept apart as mass_out_<patch>_kg and still counts in the balance."""
    vol = read_table(case, "solidsVolume", "volFieldValue.dat")
    frame = pd.DataFrame({"t_s": vol["t"], "mass_in_domain_kg": rho_s * vol[1] * volume_factor})
    dt = np.diff(frame.t_s, prepend=0.0)
    discharge = ["outlet_plane"] if "outlet_plane" in open_patches else list(open_patches)
    out_rate = np.zeros(len(frame))
    elsewhere = np.zeros(len(frame))
    for patch in open_patches:
        flux = read_table(case, f"solidsFlux_{patch}", "surfaceFieldValue.dat")
        if flux.empty:
            continue
        rate = np.interp(frame.t_s, flux["t"], flux[1], left=0.0) * volume_factor
        if patch in discharge:
            out_rate += rate
        else:
            frame[f"mass_out_{patch}_kg"] = np.cumsum(rate * dt)
            elsewhere += rate
    frame["mass_out_kg"] = np.cumsum(out_rate * dt)
    frame["mass_flow_out_kg_s"] = out_rate
    return Balance(frame, initial_mass_kg, np.cumsum(elsewhere * dt))


def bed_heights(case: Path, slices: list[tuple[float, float]]) -> pd.DataFrame:
    """Bed height (alpha = 0.1 crossing of the slice-averaged profile) at each sample time."""
    profiles = {}
    for i, _ in enumerate(slices):
        table = read_table(case, f"slice{i:03d}", "volFieldValue.dat")
        if not table.empty:
            profiles[i] = table.set_index("t")[1]
    if not profiles:
        return pd.DataFrame(columns=["t_s", "bed_height_m"])
    frame = pd.DataFrame(profiles).dropna()
    centres = np.array([0.5 * (lo + hi) for lo, hi in slices])[list(frame.columns)]
    heights = [bed_height_m(centres, row.to_numpy()) for _, row in frame.iterrows()]
    return pd.DataFrame({"t_s": frame.index.to_numpy(), "bed_height_m": heights})


def bounds(case: Path) -> dict:
    """Worst alpha and Theta seen over the run (fieldMinMax, every step)."""
    raw = case / "postProcessing" / "alphaBounds"
    if not raw.exists():
        return {}
    worst = {"alpha_min": math.inf, "alpha_max": -math.inf, "theta_min": math.inf,
             "theta_max": -math.inf, "nan_seen": False}
    for path in raw.glob("*/fieldMinMax.dat"):
        for line in path.read_text().splitlines():
            if line.startswith("#") or not line.strip():
                continue
            # t, field, min, (location), max, (location) [, processor columns in parallel]
            parts = line.replace("(", " ").replace(")", " ").split()
            name = parts[1]
            numbers = [float(x) for x in parts[2:]]
            # serial rows carry min, its location, max, its location (8 numbers); parallel
            # rows add the processor of each (10 numbers)
            lo, hi = numbers[0], numbers[5] if len(numbers) >= 10 else numbers[4]
            if any(math.isnan(v) or math.isinf(v) for v in (lo, hi)):
                worst["nan_seen"] = True
                continue
            key = "alpha" if name.startswith("alpha") else "theta"
            worst[f"{key}_min"] = min(worst[f"{key}_min"], lo)
            worst[f"{key}_max"] = max(worst[f"{key}_max"], hi)
    return worst


def downsample(frame: pd.DataFrame, rows: int = MAX_TIMESERIES_ROWS) -> pd.DataFrame:
    if len(frame) <= rows:
        return frame
    keep = np.unique(np.linspace(0, len(frame) - 1, rows).round().astype(int))
    return frame.iloc[keep]
