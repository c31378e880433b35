"""The two things every run hands back, whatever the engine (notes/design.md):

- timeseries.csv: one row per output time, columns with units in their names;
- run.json: what ran, at what cost, with which models, and whether it finished.

Engines write these through this module only, and the comparison layer reads only
these, so a column or key means the same for OpenFOAM and LIGGGHTS.
"""
from __future__ import annotations

import json
import math
import os
import resource
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Iterable

import pandas as pd

from ..paths import RESULTS
from . import provenance

#: every engine writes these columns (NaN where a scene has none, e.g. no bed height)
TIMESERIES_COLUMNS = ("t_s", "mass_in_domain_kg", "mass_out_kg", "bed_height_m")

STATUSES = ("running", "complete", "failed", "interrupted", "refused")
#: a record written with one of these has ended (ended_utc is set then)
FINAL_STATUSES = ("complete", "failed", "interrupted", "refused")


#: the folder run_dir places results in; results_under() moves it for a block of runs
_ROOT: list[Path] = [RESULTS]


@contextmanager
def results_under(root: Path):
    """Every run_dir() inside the block lies below `root` instead of results/: the
    stability matrix (powderbench.stress) runs the engines' own entry points into
    results/stress/<case>/, so its extreme variants never mix with (or are reused as)
    the normal results that the comparison layer collects."""
    _ROOT.append(Path(root))
    try:
        yield Path(root)
    finally:
        _ROOT.pop()


def run_dir(scene: str, engine: str, level: str, variant: str | None = None) -> Path:
    """results/<scene>/<engine>/<level>/ (a variant, e.g. one sweep value, below it)."""
    base = _ROOT[-1] / scene / engine / level
    return base / variant if variant else base


@dataclass
class RunRecord:
    scene: str
    scene_hash: str
    engine: str                   # "continuum" or "dem"
    engine_version: str
    level: str
    code_hash: str                # hash of the code that made the result (for reuse)
    variant: str | None = None
    status: str = "running"
    message: str = ""             # the failure / refusal message, verbatim where possible
    cells: int | None = None
    particles: int | None = None
    time_step_s: float | None = None      # mean time step
    steps: int = 0
    simulated_s: float = 0.0
    target_simulated_s: float = 0.0
    wall_s: float = 0.0
    cpu_s: float = 0.0
    peak_memory_MiB: float = 0.0
    mpi_ranks: int = 1
    mass_balance_error: float | None = None
    models: list[dict] = field(default_factory=list)   # selection.Choice dicts
    warnings: list[str] = field(default_factory=list)
    extra: dict = field(default_factory=dict)          # engine-specific facts, stated
    # provenance (runs/provenance.py): filled on the first write, kept after that
    schema_version: int = provenance.SCHEMA_VERSION
    commit: str = ""              # project commit the run was made with
    tree_clean: bool | None = None    # False: tracked files differed from the commit
    scene_file_hash: str | None = None   # scene_hash of scenes/<scene>.toml at the run
    packages: dict = field(default_factory=dict)       # Debian package -> version
    machine: dict = field(default_factory=dict)        # cores, cpu_model
    started_utc: str = ""
    ended_utc: str = ""           # last write with a final status
    archive: dict = field(default_factory=dict)        # set when copied into benchmarks/
    # what the solver read and which solver read it (runs/manifest.py); {} before schema 3
    inputs: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status {self.status!r} not in {STATUSES}")

    @property
    def complete(self) -> bool:
        return self.status == "complete"

    def write(self, directory: Path, stamp: bool = True) -> Path:
        """run.json, atomically. `stamp` fills the provenance a new record lacks and the
        end time of a final status; stamp=False writes a finished run as it is (a copy)."""
        if stamp:
            provenance.stamp(self)
            if self.status in FINAL_STATUSES and not self.ended_utc:
                self.ended_utc = provenance.utc_now()
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / "run.json"
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(asdict(self), indent=2, default=_json_default) + "\n")
        os.replace(tmp, path)  # never leave a half-written record behind
        return path

    @classmethod
    def read(cls, directory: Path) -> "RunRecord":
        data = json.loads((directory / "run.json").read_text())
        data.setdefault("schema_version", 1)   # written before run.json had provenance
        return cls(**data)


def _json_default(value):
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {value!r}")


def write_timeseries(directory: Path, rows: pd.DataFrame | Iterable[dict]) -> Path:
    """Write timeseries.csv with the standard columns first (missing ones as NaN)."""
    frame = rows if isinstance(rows, pd.DataFrame) else pd.DataFrame(list(rows))
    for column in TIMESERIES_COLUMNS:
        if column not in frame:
            frame[column] = math.nan
    extra = [c for c in frame.columns if c not in TIMESERIES_COLUMNS]
    bad = [c for c in extra if not _has_unit_suffix(c)]
    if bad:
        raise ValueError(f"timeseries columns need a unit suffix (e.g. _kg, _s, _m): {bad}")
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "timeseries.csv"
    frame[list(TIMESERIES_COLUMNS) + extra].sort_values("t_s").to_csv(path, index=False)
    return path


def read_timeseries(directory: Path) -> pd.DataFrame:
    return pd.read_csv(directory / "timeseries.csv")


UNIT_SUFFIXES = ("_s", "_kg", "_m", "_kg_s", "_m_s", "_m2_s2", "_Pa", "_J", "_count", "_1")


def _has_unit_suffix(column: str) -> bool:
    return column.endswith(UNIT_SUFFIXES)


def children_peak_memory_MiB() -> float:
    """Peak resident memory of finished child processes (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0


def children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def mass_balance_error(mass_in_domain_kg: float, mass_out_kg: float, initial_mass_kg: float) -> float:
    """|m_domain + m_out - m0| / m0 (issue 4; must stay under 1e-3 for the continuum)."""
    return abs(mass_in_domain_kg + mass_out_kg - initial_mass_kg) / initial_mass_kg
