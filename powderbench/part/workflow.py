"""What `powderbench part` runs for a request: one program, the search's programs, or the
search's stored runs only (report.py then writes their report); the DEM checks beside
them; the named regions, checked against the part before any run; and the search as a
Slurm job array (one program a task, the report a job after them)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .archiving import archive_done
from .surface import PartRefusal


@dataclass(frozen=True)
class PartRequest:
    """The part, its powder and level, and what is asked of it (the command's options)."""
    part: str                           # the cavity's STL
    units: str = "mm"
    outlet: str = "outlet"
    powder: str = "in625"
    level: str = "smoke"
    program: str | None = None          # a program file, or None with search
    search: bool = False
    search_seconds: float | None = None
    search_index: int | None = None     # one program of the design only (a Slurm task)
    report_only: bool = False           # with search: the runs stored, none run
    archive: bool = False               # each complete run into benchmarks/ as it finishes
    regions: tuple[str, ...] = ()       # NAME=x0,y0,z0,x1,y1,z1 in units
    force: bool = False

    @property
    def where(self) -> tuple[str, str, str]:
        return self.part, self.units, self.outlet


def regions(req: PartRequest) -> list:
    """The named boxes parsed and checked against the part's bounds before any run."""
    from .check import check_and_mesh
    from .regions import check_regions, parse_region
    boxes = [parse_region(text, req.units) for text in req.regions]
    if boxes:
        check_regions(boxes, check_and_mesh(*req.where, req.level)["bounds_m"])
    return boxes


def drain(req: PartRequest) -> tuple[list, object]:
    """The continuum runs the request asks for (ranked where a search), run or read, and
    the program file's program (None with search)."""
    from . import run as part_run, search
    from .program import load_program
    if req.search and req.report_only:
        return search.searched_runs(*req.where, req.powder, req.level, req.search_seconds), None
    if req.search:
        return search.search_programs(*req.where, req.powder, req.level, req.search_seconds,
                                      req.search_index, force=req.force, keep=req.archive), None
    if not req.program:
        raise PartRefusal("give --program PROGRAM.toml (parts/programs/ has examples) or --search")
    program = load_program(req.program)
    run = part_run.run_part(*req.where, req.powder, program, req.level, force=req.force)
    said = archive_done(run) if req.archive else ""
    if said:
        print(said)
    return [run], program


def dem_checks(req: PartRequest, runs: list, program=None) -> list[tuple[str, object, object]]:
    """(role, continuum run, DEM run or None) of the DEM's checks: with a search, its best,
    worst and best unvibrated programs (stored ones only with report_only); else `program`."""
    from . import dem
    if req.search:
        return dem.cross_check(*req.where, req.powder, req.level, runs, run=not req.report_only)
    return [("this program", runs[0], dem.run_part_dem(*req.where, req.powder, program,
                                                       req.level, force=req.force))]


def search_on_slurm(req: PartRequest, options, wait: bool) -> int:
    """The search as a job array (one program per task) and its report as a job after it;
    the part is meshed here first, so a bad part is refused before anything is queued."""
    from ..slurm import Task, python_argv, submit_and_tell
    from .search import prepare
    mesh, programs = prepare(*req.where, req.level, req.search_seconds)
    name = Path(mesh["directory"]).parent.parent.name
    common = [str(Path(req.part).resolve()), "--units", req.units, "--outlet", req.outlet,
              "--powder", req.powder, "--level", req.level, "--search"]
    if req.search_seconds is not None:
        common += ["--search-seconds", repr(req.search_seconds)]
    if req.archive:
        common.append("--archive")
    tasks = [Task(python_argv("part", *common, "--search-index", str(i)), name, "continuum",
                  level=req.level) for i in range(len(programs))]
    return submit_and_tell(tasks, req.level, f"pb-{name}", options,
                           python_argv("part", *common, "--report-only",
                                       *[a for text in req.regions for a in ("--region", text)]),
                           wait)
