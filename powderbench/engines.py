"""The engines, found by name (run-time selection in the spirit of OpenFOAM's): every
command loops over ENGINES and asks an Engine, never an engine's name, what differs.

An engine is one module holding `ENGINE`, an instance of an Engine subclass, plus one line
in ENGINES. The subclass states the few things that differ between engines: how a scene
is run, which runs a scene asks of it, where it has no valid model, and how its run.json
reads (size, throughput, plane depth, reductions). The rest (collecting, comparing,
reporting, trade-off, stability matrix) is written once against this interface.
"""
from __future__ import annotations

import importlib
import math
from pathlib import Path
from typing import TYPE_CHECKING

# ALPHA_SLACK is read from here by the engines so that a stress knob can set it for one case
from .runs.limits import ALPHA_SLACK, MASS_BALANCE_LIMIT  # noqa: F401
from .scenes import Scene, select_models
from .scenes.selection import Choice

if TYPE_CHECKING:      # the registry stays light: every CLI call loads it
    from .runs.record import RunRecord

#: name -> the module that holds ENGINE; "model" engines first, in the order tables use
ENGINES = {"continuum": "powderbench.continuum.engine",
           "dem": "powderbench.dem.engine",
           "analytic": "powderbench.analytic.engine"}
NAMES = tuple(ENGINES)

#: a model engine is a competitor (cost ratios, Pareto fronts, break-evens); a reference
#: engine is a line to compare with, never a competitor
MODEL, REFERENCE = "model", "reference"
#: what a report says of a (scene, engine) that the engine has no valid model for
NOT_APPLICABLE = "not applicable"


def number(x) -> float:
    """A run.json value as a float; NaN where it is missing or not a number."""
    try:
        return float(x) if x is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


def model_tolerances(flow: float, bed: float, steps: float, simulated: float) -> dict:
    """The smoke bands of a model engine: relative ones for the flow metrics (drained
    share, Eq 39 rate), the bed heights, the step count and the simulated time; the mass
    balance as an upper limit; the size exact."""
    return {"drained_fraction": (flow, "band"), "rate_kg_s": (flow, "band"),
            "bed_mean_m": (bed, "band"), "bed_median_m": (bed, "band"),
            "mass_balance_error": (0.0, "max"), "size": (0.0, "band"),
            "steps": (steps, "band"), "simulated_s": (simulated, "band")}


class NotApplicable(Exception):
    """The engine has no valid model of the scene: neither refused input nor a failure."""


class Engine:
    name: str = ""
    label: str = ""               # how prose names it ("DEM")
    role: str = MODEL
    size_unit: str = ""           # what its size counts: "cells", "particles", ""
    throughput_unit: str = ""
    color: str = "0.4"            # for figures
    marker: str = "o"
    #: run options (`powderbench run --<flag>`) it takes: {attribute: help}
    options: dict[str, str] = {}
    #: smoke regression bands (comparisons/thresholds.py): metric -> (relative tolerance,
    #: "band" or "max"); what rounding on another CPU can move the engine's numbers by
    tolerances: dict[str, tuple[float, str]] = {}

    class RefusedScene(ValueError):
        """Input the engine refuses before any compute."""

    # ------------------------------------------------------------------- running
    def run(self, scene: Scene, level: str, np_ranks: int = 1, *, force: bool = False,
            variant: str | None = None, options: dict | None = None) -> list[RunRecord]:
        raise NotImplementedError

    def note_how_to_open(self, records: list[RunRecord]) -> list[RunRecord]:
        """Write README.txt into each run's folder: the ParaView command that opens it
        (files relative to the folder) and the `powderbench view` line that opens both
        engines' runs of the scene side by side. Returns the records."""
        from .runs.record import run_dir
        for r in records:
            d = run_dir(r.scene, self.name, r.level, r.variant or None)
            files = self.viewer_files(d) if d.is_dir() else []
            if not files:
                continue
            variant = f" --variant {r.variant}" if r.variant else ""
            (d / "README.txt").write_text(
                f"{r.scene} / {self.name} / {r.level}{' / ' + r.variant if r.variant else ''}: "
                f"status {r.status}\n\nOpen in ParaView, from this folder:\n  paraview "
                + " ".join(str(f.relative_to(d)) for f in files)
                + f"\n\nBoth engines' runs side by side: powderbench view {r.scene} --level "
                f"{r.level}{variant}\n(this engine's only: add --engine {self.name})\n")
        return records

    def variants(self, scene: Scene) -> list[str]:
        """The runs a scene asks of the engine, by the folder names its runner writes
        ('' for the scene itself)."""
        return [""]

    def variant_scenes(self, scene: Scene) -> list[tuple[str, Scene]]:
        """(folder name, the scene it runs) of each run `variants` names."""
        return [("", scene)]

    def code_hash(self) -> str:
        raise NotImplementedError

    def input_manifest(self, scene: Scene, record: RunRecord) -> dict:
        """The input manifest (runs/manifest.py) that the code checked out now writes for
        the run `record` of `scene`: its inputs written again into a scratch folder, with the
        values the run derived mid-run (record.inputs["derived"]), and nothing run."""
        raise NotImplementedError(f"engine {self.name}: no input manifest")

    def not_applicable(self, scene: Scene) -> str | None:
        """Why the engine has no valid model of this scene; None where it has one."""
        return None

    def models(self, scene: Scene) -> list[Choice]:
        """The sub-models the engine runs for the scene, on or off, each with its reason."""
        return select_models(scene).for_engine(self.name)

    def absolute_tolerance(self, metric: str, row: dict) -> float:
        """The floor under a relative band, for values near zero (nothing drained yet)."""
        return 0.0

    def bounds(self, record: RunRecord, alpha_max: float) -> tuple[bool, str]:
        """(within physical bounds, the bounds in words) of a finished run, for the
        stability matrix: mass conserved, and whatever else the engine records."""
        err = record.mass_balance_error
        ok = err is not None and math.isfinite(err) and err <= MASS_BALANCE_LIMIT
        return ok, (f"mass balance {err:.2g}" if err is not None else "mass balance ?") + \
            ("" if ok else "; OUT: mass balance")

    # ------------------------------------------------------------ reading a record
    def size(self, record: RunRecord) -> float:
        return math.nan

    def throughput(self, record: RunRecord) -> float:
        """Work units per CPU second (cell-steps, particle-steps)."""
        return math.nan

    def depth_m(self, record: RunRecord, scene: Scene) -> float:
        """The depth a plane scene's rate is divided by (the slot's or the box's)."""
        return getattr(scene.geometry, "depth_m", 1.0)

    def fill_fraction(self, record: RunRecord) -> float:
        """The share of the scene's fill the run holds; NaN for an engine that never
        reduces it."""
        return math.nan

    def vibration_model(self, record: RunRecord, frequency_Hz: float | None) -> str:
        return ""

    def viewer_files(self, run_dir: Path) -> list[Path]:
        """What ParaView opens of a run (none for an engine that writes no fields)."""
        return []

    def picture(self, run_dir: Path, scene: Scene, title: str, out: Path) -> Path | None:
        """A PNG of the powder in the run at `out` (powderbench/pictures.py), or None when
        the engine draws none or the run left nothing to draw."""
        return None

    def full_run(self, record: RunRecord, scene: Scene) -> tuple[float, str]:
        """(CPU s, rule) of the whole operation (operations.run_time_s) at this run's size."""
        sim = number(record.simulated_s)
        per_sim = number(record.cpu_s) / sim if sim > 0 else math.nan
        return (per_sim * scene.operations.run_time_s,
                f"this level's CPU s per simulated s x operations.run_time_s = "
                f"{scene.operations.run_time_s:g} s (same size)")


def get(name: str) -> Engine:
    if name not in ENGINES:
        raise ValueError(f"engine = {name!r}: allowed {', '.join(ENGINES)}")
    try:
        module = importlib.import_module(ENGINES[name])
    except ModuleNotFoundError as err:
        if err.name and ENGINES[name].startswith(err.name):
            raise NotImplementedError(f"--engine {name}: not implemented yet "
                                      f"({ENGINES[name]} is missing)") from None
        raise
    return module.ENGINE


def _of_role(role: str) -> tuple[str, ...]:
    out = []
    for name in NAMES:
        try:
            if get(name).role == role:
                out.append(name)
        except NotImplementedError:     # named by `powderbench run --engine NAME` when asked
            continue
    return tuple(out)


def models() -> tuple[str, ...]:
    """The competing engines, in registry order."""
    return _of_role(MODEL)


def references() -> tuple[str, ...]:
    return _of_role(REFERENCE)


def variant_names(name: str, scene: Scene) -> list[str]:
    return get(name).variants(scene)


def same_sweep_value(variant: str, names) -> list[str]:
    """The run folders among `names` that ran the sweep value `variant`: the engines name
    a value's runs alike, the continuum adding its vibration representation
    (frequency_Hz_25 -> frequency_Hz_25_wall_heat_flux); the paper's (wall heat flux) first."""
    ours = [n for n in names if n == variant or n.startswith(f"{variant}_")]
    return sorted(ours, key=lambda n: "wall_heat_flux" not in n)


def code_hash(name: str) -> str:
    return get(name).code_hash()
