"""Run the stability matrix through the engines' own entry points.

Each case runs `run_scene` of its engine (the same call as `powderbench run --set`),
inside results_under(results/stress/<case-id>/), so its results never overwrite or mix
with the normal ones. What happened is then classified (refused / completes / stops /
out of bounds / crashed), the bounds are checked again here from run.json, independently
of the engine's own check, and matched against the case's written expectation.

One case's failure or crash never stops the others. A case whose definition and engine
code are unchanged reuses its recorded observation (results/stress/<id>/stress.json);
`force` runs it again. An interrupted case resumes through the engine's own resume.
"""
from __future__ import annotations

import importlib
import json
import math
import time
import traceback
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .. import engines
from ..paths import RESULTS
from ..runs.record import RunRecord, children_cpu_s, results_under
from .matrix import Case

STRESS_ROOT = RESULTS / "stress"


@dataclass
class Observed:
    case: str
    engine: str
    scene: str
    what: str
    expected: str
    observed: str                 # refused | completes | stops | out of bounds | crashed | interrupted | left running | not applicable
    met: bool
    why: str                      # why the expectation is (not) met
    message: str = ""
    warnings: list[str] = field(default_factory=list)
    statuses: list[str] = field(default_factory=list)   # one per engine run (variant)
    steps: int = 0
    time_step_s: float | None = None
    simulated_s: float = 0.0
    target_s: float = 0.0
    worst_bound: str = ""
    bounds_ok: bool | None = None
    cpu_s: float = 0.0
    wall_s: float = 0.0
    case_hash: str = ""
    code_hash: str = ""
    run_dirs: list[str] = field(default_factory=list)
    bed_speed_m_s: float | None = None   # "rests" cases: the settled bed's largest speed
    reached: dict | None = None          # the stressed quantities as reached (stress/reach.py)
    reach_text: str = ""
    known: str = ""                      # the case's known miss (matrix.Case.known)

    @property
    def verdict(self) -> str:
        """'met', 'missed', 'known miss' or 'known miss now met' (a stale note)."""
        if self.known:
            return "known miss now met" if self.met else "known miss"
        return "met" if self.met else "missed"

    @property
    def passes(self) -> bool:
        """What `make stress` counts: met, or a known miss still missed."""
        return self.verdict in ("met", "known miss")

    def write(self, directory: Path) -> None:
        directory.mkdir(parents=True, exist_ok=True)
        (directory / "stress.json").write_text(json.dumps(asdict(self), indent=2, default=str) + "\n")

    @classmethod
    def read(cls, directory: Path) -> "Observed":
        return cls(**json.loads((directory / "stress.json").read_text()))


# ------------------------------------------------------------------- matching
def matches(expect, observed: str, message: str, warnings: list[str],
            bed_speed_m_s: float | None = None) -> tuple[bool, str]:
    """Does what happened meet the written expectation? (met, why)."""
    frag = expect.fragment.lower()
    if expect.outcome == "holds":
        if observed in ("completes", "refused", engines.NOT_APPLICABLE):
            return True, f"holds: {observed}"
        return False, f"an accepted input {observed} at run time: validation should refuse it"
    want = {"completes": "completes", "warns": "completes", "refused": "refused",
            "stops": "stops", "rests": "completes",
            engines.NOT_APPLICABLE: engines.NOT_APPLICABLE}[expect.outcome]
    if observed != want:
        return False, f"expected {expect.text()}, observed {observed}"
    if expect.outcome == "rests":
        if bed_speed_m_s is None:
            return False, "completed, but no settled bed to measure (no cell above the threshold)"
        if not bed_speed_m_s < expect.speed_limit_m_s:
            return False, (f"completed, but the bed creeps: {1e3 * bed_speed_m_s:.3g} mm/s "
                           f"against {1e3 * expect.speed_limit_m_s:.3g} mm/s")
        return True, f"as expected: bed speed {1e3 * bed_speed_m_s:.3g} mm/s"
    if expect.outcome == "warns" and frag not in " ".join(warnings + [message]).lower():
        return False, f"completed, but no warning contains \"{expect.fragment}\""
    if expect.outcome in ("refused", "stops", engines.NOT_APPLICABLE) and frag not in message.lower():
        return False, f"{observed}, but the message lacks \"{expect.fragment}\""
    return True, f"as expected: {expect.text()}"


# --------------------------------------------------------------------- bounds
def check_bounds(record: RunRecord, alpha_max: float) -> tuple[bool, str]:
    """(within bounds, worst bound in words) from a run record:
    each engine's own (Engine.bounds)."""
    return engines.get(record.engine).bounds(record, alpha_max)


# ---------------------------------------------------------------------- knobs
@contextmanager
def knobs(settings: dict):
    """Set module-level engine settings ("package.module.NAME": value) for one case and
    restore them after. A name that does not exist is an error: a renamed setting must
    not silently leave the case running the default."""
    saved = []
    try:
        for dotted, value in settings.items():
            module_name, _, name = dotted.rpartition(".")
            module = importlib.import_module(module_name)
            if not hasattr(module, name):
                raise AttributeError(f"stress knob {dotted}: {module_name} has no {name}")
            saved.append((module, name, getattr(module, name)))
            setattr(module, name, value)
        yield
    finally:
        for module, name, old in reversed(saved):
            setattr(module, name, old)


def _code_hash(engine: str) -> str:
    """The engine's own code hash and this package's (plus the --set parser), so a
    recorded observation is reused only while nothing that made it changed."""
    import hashlib
    h = hashlib.sha256(engines.code_hash(engine).encode())
    here = Path(__file__).resolve().parent
    # the engine's description judges bounds and records solver deaths: part of the case
    described = [here.parent / "engines.py", here.parent / engine / "engine.py"]
    # how a case is run and judged; what a case is (matrix.py, edges.py) is in its own hash
    judges = [here / name for name in ("runner.py", "reach.py", "rest.py")]
    for path in judges + [here.parent / "scenes" / "overrides.py"] + described:
        if path.exists():
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


# ------------------------------------------------------------------------ run
def run_case(case: Case, force: bool = False, root: Path = STRESS_ROOT) -> Observed:
    from ..scenes.overrides import apply_overrides
    from ..scenes import SceneError, load_scene
    directory = root / case.id
    code = _code_hash(case.engine)
    if not force and (directory / "stress.json").exists():
        try:
            old = Observed.read(directory)
            # refusals and crashes cost nothing to repeat: only runs are reused
            if old.case_hash == case.hash() and old.code_hash == code and \
                    old.observed not in ("interrupted", "refused", "crashed", "left running",
                                         engines.NOT_APPLICABLE):
                old.what, old.known = case.what, case.known
                return old
        except (ValueError, TypeError):
            pass
    base = dict(case=case.id, engine=case.engine, scene=case.scene, what=case.what,
                expected=case.expect.text(), case_hash=case.hash(), code_hash=code)
    wall0, cpu0 = time.monotonic(), children_cpu_s()
    records: list[RunRecord] = []
    alpha_max = alpha_floor = math.nan
    scene = None
    engine = engines.get(case.engine)
    refused = engine.RefusedScene
    try:
        with results_under(directory), knobs(case.knobs):
            scene, _ = apply_overrides(load_scene(case.scene),
                                       list(case.overrides))
            alpha_max = scene.powder.alpha_max
            alpha_floor = scene.powder.alpha_min_friction
            # a changed definition (e.g. a knob, which no scene hash sees) runs afresh
            records = engine.run(scene, case.level, 1, force=force or _changed(directory, case),
                                 variant=case.id, options=case.options or None)
    except (SceneError, refused) as err:
        obs = Observed(**base, observed="refused", met=False, why="", message=str(err))
    except engines.NotApplicable as why:
        obs = Observed(**base, observed=engines.NOT_APPLICABLE, met=False, why="", message=str(why))
    except KeyboardInterrupt:
        Observed(**base, observed="interrupted", met=False, why="interrupted by the user").write(directory)
        raise
    except Exception as err:  # noqa: BLE001 - a crash of one case is an observation
        obs = Observed(**base, observed="crashed", met=False, why="",
                       message=f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}")
    else:
        obs = _from_records(base, records, alpha_max)
    obs.wall_s = time.monotonic() - wall0
    obs.cpu_s = sum(r.cpu_s for r in records) or (children_cpu_s() - cpu0)
    if case.expect.outcome == "rests" and obs.observed == "completes":
        obs.bed_speed_m_s = _bed_speed(directory, records, alpha_floor)
    obs.met, obs.why = matches(case.expect, obs.observed, obs.message, obs.warnings,
                               obs.bed_speed_m_s)
    if case.reaches and obs.observed == "completes":
        _judge_reach(obs, case, _run_dirs(directory, records), records, scene)
    obs.known = case.known
    _mark(directory, case)
    obs.write(directory)
    return obs


def _from_records(base: dict, records: list[RunRecord], alpha_max: float) -> Observed:
    statuses = [r.status for r in records]
    bounds = [check_bounds(r, alpha_max) for r in records if r.status in ("complete", "failed")]
    ok = all(b[0] for b in bounds) if bounds else None
    messages = [r.message for r in records if r.message]
    warnings = sorted({w for r in records for w in r.warnings})
    if any(s == "interrupted" for s in statuses):
        observed = "interrupted"
    elif any(s == "running" for s in statuses):
        observed = "left running"    # a record that ended without saying how: never "stops"
    elif any(s != "complete" for s in statuses):
        observed = "stops"
    elif not ok:
        observed = "out of bounds"   # the engine called it complete; the bounds did not
    else:
        observed = "completes"
    worst = max(records, key=lambda r: (r.status != "complete", r.steps))
    return Observed(**base, observed=observed, met=False, why="",
                    message="; ".join(dict.fromkeys(messages)), warnings=warnings,
                    statuses=statuses, steps=min(r.steps for r in records),
                    time_step_s=worst.time_step_s,
                    simulated_s=min(r.simulated_s for r in records),
                    target_s=max(r.target_simulated_s for r in records),
                    worst_bound=" | ".join(b[1] for b in bounds), bounds_ok=ok,
                    run_dirs=[str(Path(r.extra.get("run_dir", ""))) for r in records
                              if r.extra.get("run_dir")])


def _judge_reach(obs: Observed, case: Case, run_dirs: list[Path], records: list[RunRecord],
                 scene) -> None:
    """Every stressed quantity of the case as reached; the first one missed fails it."""
    from . import reach
    obs.reached, texts = {}, []
    for want in case.reaches:
        value = reach.reached(want, run_dirs, records, scene)
        ok, text = reach.verdict(want, value)
        obs.reached[want.quantity] = value
        texts.append(text)
        if not ok and obs.met:
            obs.met, obs.why = False, text
    obs.reach_text = "; ".join(texts)


def _run_dirs(directory: Path, records: list[RunRecord]) -> list[Path]:
    """The run folders of a case's runs, under the case's results root."""
    runs = [directory / r.scene / r.engine / r.level / (r.variant or "") for r in records]
    return [d for d in runs if d.is_dir()]


def _case_dirs(directory: Path, records: list[RunRecord]) -> list[Path]:
    """The continuum case folders of a case's runs."""
    return [d / "case" for d in _run_dirs(directory, records) if (d / "case").is_dir()]


def _bed_speed(directory: Path, records: list[RunRecord], alpha_floor: float) -> float | None:
    """The largest settled-bed speed over the case's continuum runs (their case/ folders,
    under the case's results root)."""
    from .rest import bed_speed_m_s
    speeds = [bed_speed_m_s(case, alpha_floor) for case in _case_dirs(directory, records)]
    speeds = [v for v in speeds if v is not None]
    return max(speeds) if speeds else None


def _changed(directory: Path, case: Case) -> bool:
    marker = directory / "case.hash"
    return not marker.exists() or marker.read_text().strip() != case.hash()


def _mark(directory: Path, case: Case) -> None:
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "case.hash").write_text(case.hash() + "\n")


def run_matrix(cases: list[Case], force: bool = False, root: Path = STRESS_ROOT,
               echo=print) -> list[Observed]:
    """Every case in turn (one solver process at a time); a case's failure or crash is
    recorded and the next one runs."""
    from ..progress import Tally
    out, tally = [], Tally(len(cases))
    for case in cases:
        echo(f"{case.id} ({case.engine}, {case.scene}): {case.what}; "
             f"expected {case.expect.text()}")
        tally.started()
        start = time.monotonic()
        obs = run_case(case, force=force, root=root)
        mark = {"met": "ok  ", "missed": "MISS", "known miss": "KNOWN",
                "known miss now met": "NOW MET (drop its known note)"}[obs.verdict]
        echo(f"    {mark} observed {obs.observed}: {obs.why}\n    {tally.finished(time.monotonic() - start)}")
        out.append(obs)
    return out
