"""`powderbench part ... --archive`: each complete run of the default results/ copied into
the benchmark archive as it finishes (runs/archive.py), so a search that spans sittings
keeps what each sitting ran; a run read from the archive, an unfinished one or one of a
results root of a caller's own (tests) is left as it is."""
from __future__ import annotations

from ..paths import RESULTS, shown
from ..runs import archive


def archive_done(run) -> str:
    """Archive one part run (continuum or DEM) if it may be; the line that says what happened."""
    if archive.disabled() or run.origin == "archive" or run.record.status != "complete":
        return ""
    try:
        run.directory.resolve().relative_to(RESULTS.resolve())
    except ValueError:
        return ""
    outcome = archive.archive_run(run.directory, RESULTS)
    where = shown(outcome.destination) if outcome.destination else shown(run.directory)
    return f"{outcome.action} {where}" + (f": {outcome.why}" if outcome.action == "refused" else "")
