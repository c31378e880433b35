"""The stability table: reports/stability.md and .csv from the matrix's observations.

Columns: case, engine, expected, observed, time step reached, worst bound,
message, and whether the expectation was met. The table is built from
results/stress/<case>/stress.json, so `powderbench report` can include it without
running anything.
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..paths import REPORTS
from ..reporting import markdown_table
from .runner import STRESS_ROOT, Observed

COLUMNS = ["case", "engine", "scene", "what", "expected", "observed", "met",
           "stressed quantity", "time step reached", "worst bound", "message"]
MESSAGE_CHARS = 220


def _one_line(text: str, limit: int | None = None) -> str:
    line = " ".join(str(text).split())
    return line if limit is None or len(line) <= limit else line[: limit - 3] + "..."


def _reached(o: Observed) -> str:
    if o.observed in ("refused", "crashed") or not o.statuses:
        return "-"
    dt = f", dt {o.time_step_s:.2g} s" if o.time_step_s else ""
    return f"{o.steps} steps, t = {o.simulated_s:.4g} / {o.target_s:.4g} s{dt}"


def _message(o: Observed) -> str:
    """The refusal / failure message, else the warnings the expectation is about."""
    if o.message:
        return o.message
    return "; ".join(o.warnings)


def _met(o: Observed) -> str:
    return {"met": "yes", "missed": "NO", "known miss": f"NO (known: {o.known})",
            "known miss now met": "yes, but marked known: drop the note"}[o.verdict]


def frame(observations: list[Observed], limit: int | None = None) -> pd.DataFrame:
    rows = [{"case": o.case, "engine": o.engine, "scene": o.scene, "what": o.what,
             "expected": o.expected, "observed": o.observed, "met": _met(o),
             "stressed quantity": o.reach_text or "-",
             "time step reached": _reached(o), "worst bound": o.worst_bound or "-",
             "message": _one_line(_message(o), limit) or "-"} for o in observations]
    return pd.DataFrame(rows, columns=COLUMNS)


def collect(root: Path = STRESS_ROOT) -> list[Observed]:
    """Every recorded observation of a case in the matrix, in its order (the folder of a
    case since removed or renamed is not reported)."""
    from .matrix import CASES
    order = {c.id: i for i, c in enumerate(CASES)}
    found = []
    for path in root.glob("*/stress.json") if root.exists() else []:
        try:
            found.append(Observed.read(path.parent))
        except (ValueError, TypeError):
            continue
    return sorted((o for o in found if o.case in order), key=lambda o: order[o.case])


def write(observations: list[Observed] | None = None, out: Path = REPORTS,
          name: str = "stability", title: str = "Stability matrix") -> pd.DataFrame:
    """Write reports/<name>.md and <name>.csv (full messages in the CSV); return the
    table."""
    observations = collect() if observations is None else observations
    full = frame(observations)
    out.mkdir(parents=True, exist_ok=True)
    full.to_csv(out / f"{name}.csv", index=False)
    short = frame(observations, MESSAGE_CHARS)
    met = sum(o.verdict == "met" for o in observations)
    known = sum(o.verdict == "known miss" for o in observations)
    text = [f"# {title}", "",
            f"{met} of {len(observations)} cases meet their written expectation"
            + (f", {known} are known misses of the model (explained in their note)" if known else "")
            + ". Bounds: "
            "0 <= alpha <= alphaMax + 0.01, Theta >= 0, no NaN/Inf, mass balance < 1e-3 "
            "(continuum); exact particle count balance (DEM). Written by `powderbench stress`; "
            f"full messages in {name}.csv.", "", markdown_table(short), ""]
    (out / f"{name}.md").write_text("\n".join(text))
    return full
