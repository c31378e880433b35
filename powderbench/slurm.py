"""Runs submitted to Slurm (`powderbench compare --executor slurm`): one job-array task per
`powderbench run` command, with `--ntasks` = MPI ranks, a time limit from the run's
expected cost and `--signal=B:TERM@<s>` so that a run is interrupted resumably before its
limit; the report is a job that waits for the array (`--dependency=afterany`).
Resubmitting is safe: a finished run is reused by its hashes, an interrupted one resumes.

Every submission is recorded in <results>/.slurm/<name>/ (the job script, the commands,
submission.json with the job ids, and the tasks' logs), which `powderbench status` reads.
Slurm's own commands find the cluster as usual (SLURM_CONF or /etc/slurm).
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import shlex
import shutil
import subprocess
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import paths

#: expected wall time of one run where no earlier run of it says, by level
DEFAULT_EXPECTED_S = {"smoke": 600.0, "standard": 4 * 3600.0, "fine": 24 * 3600.0}
#: the time limit: this many times the expected wall time, plus a fixed margin
TIME_FACTOR, TIME_MARGIN_S = 1.5, 300.0


@dataclass(frozen=True)
class ClusterOptions:
    """Where and how jobs are submitted; None leaves the choice to the cluster."""
    partition: str | None = None
    account: str | None = None
    time_limit_min: int | None = None    # None: from the runs' expected wall time
    signal_lead_s: int = 120             # SIGTERM this long before the limit
    extra: tuple[str, ...] = ()          # further sbatch options, verbatim


@dataclass
class Task:
    """One array task: a command that makes one run (or one stability case), what it is
    expected to cost, and where its run.json is (scene, engine, level; level "" for a
    stability case, whose record is its stress.json)."""
    argv: list[str]
    scene: str
    engine: str
    ranks: int = 1
    expected_s: float = math.nan
    level: str = ""


@dataclass
class Submission:
    name: str
    level: str
    folder: str
    array_job: str
    report_job: str | None
    tasks: list[dict] = field(default_factory=list)
    submitted_utc: str = ""

    def write(self) -> None:
        (Path(self.folder) / "submission.json").write_text(json.dumps(asdict(self), indent=2) + "\n")


class SlurmError(RuntimeError):
    pass


def available() -> str | None:
    """None when sbatch can reach a cluster, else why not."""
    if shutil.which("sbatch") is None:
        return "sbatch not found (Debian: apt-get install slurm-client)"
    probe = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=30)
    if probe.returncode != 0:
        return f"sinfo failed: {probe.stderr.strip() or probe.stdout.strip()}"
    return None


def time_limit_min(tasks: list[Task], options: ClusterOptions, level: str) -> int:
    if options.time_limit_min:
        return options.time_limit_min
    expected = [t.expected_s for t in tasks if math.isfinite(t.expected_s)]
    worst = max(expected) if expected else DEFAULT_EXPECTED_S.get(level, DEFAULT_EXPECTED_S["fine"])
    return max(5, math.ceil((TIME_FACTOR * worst + TIME_MARGIN_S) / 60))


def array_script(tasks: list[Task], folder: Path, name: str, minutes: int,
                 options: ClusterOptions) -> str:
    ranks = max(t.ranks for t in tasks)
    lines = ["#!/bin/bash", f"#SBATCH --job-name={name}", f"#SBATCH --array=0-{len(tasks) - 1}",
             f"#SBATCH --output={folder}/task_%a.out", f"#SBATCH --ntasks={ranks}",
             f"#SBATCH --time={minutes}", f"#SBATCH --signal=B:TERM@{options.signal_lead_s}",
             f"#SBATCH --chdir={paths.REPO}"]
    lines += [f"#SBATCH --partition={options.partition}"] if options.partition else []
    lines += [f"#SBATCH --account={options.account}"] if options.account else []
    lines += [f"#SBATCH {x}" for x in options.extra]
    lines += [f"export {k}={shlex.quote(v)}" for k, v in _roots().items()]
    lines += ["# the task's command replaces this shell, so Slurm's SIGTERM reaches the run",
              f"mapfile -t RUNS < {shlex.quote(str(folder / 'runs.txt'))}",
              'eval "exec ${RUNS[$SLURM_ARRAY_TASK_ID]}"', ""]
    return "\n".join(lines)


def _roots() -> dict[str, str]:
    """The results and report roots a job must use: stated in its script, so that a site
    which does not export the submitting shell's environment still writes where `status`
    reads."""
    return {"POWDERBENCH_RESULTS": str(paths.RESULTS), "POWDERBENCH_REPORTS": str(paths.REPORTS)}


def submit(tasks: list[Task], level: str, name: str, options: ClusterOptions = ClusterOptions(),
           report_argv: list[str] | None = None, wait: bool = False) -> Submission:
    """Submit the tasks as one array and, when given, the report as a job after it."""
    if not tasks:
        raise SlurmError("nothing to submit")
    why = available()
    if why:
        raise SlurmError(why)
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    folder = paths.RESULTS / ".slurm" / f"{stamp}-{name}"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "runs.txt").write_text("".join(shlex.join(t.argv) + "\n" for t in tasks))
    minutes = time_limit_min(tasks, options, level)
    script = folder / "array.sh"
    script.write_text(array_script(tasks, folder, name, minutes, options))
    array_id = _sbatch([str(script)])
    sub = Submission(name, level, str(folder), array_id, None,
                     [dict(asdict(t), index=i) for i, t in enumerate(tasks)], stamp)
    sub.write()        # before the report job: the array runs whatever happens to that
    if report_argv:
        extra = [f"--partition={options.partition}"] if options.partition else []
        extra += [f"--account={options.account}"] if options.account else []
        env = " ".join(f"{k}={shlex.quote(v)}" for k, v in _roots().items())
        sub.report_job = _sbatch([f"--job-name={name}-report", f"--dependency=afterany:{array_id}",
                                  f"--output={folder}/report.out", f"--chdir={paths.REPO}",
                                  "--ntasks=1", "--time=30", *extra, *(["--wait"] if wait else []),
                                  f"--wrap=env {env} {shlex.join(report_argv)}"], wait=wait)
        sub.write()
    return sub


def _sbatch(args: list[str], wait: bool = False) -> str:
    proc = subprocess.run(["sbatch", "--parsable", *args], capture_output=True, text=True,
                          timeout=None if wait else 60)
    job = proc.stdout.strip().split(";")[0].splitlines()[0] if proc.stdout.strip() else ""
    if not job.isdigit() or (proc.returncode != 0 and not wait):
        raise SlurmError(f"sbatch {' '.join(args[:3])} ...: exit {proc.returncode}: "
                         f"{proc.stderr.strip() or proc.stdout.strip()}")
    return job


# ----------------------------------------------------------------------------- status
def submissions(root: Path | None = None) -> list[Submission]:
    base = (root or paths.RESULTS) / ".slurm"
    out = []
    for f in sorted(base.glob("*/submission.json")):
        try:
            out.append(Submission(**json.loads(f.read_text())))
        except (ValueError, TypeError):
            continue
    return out


def job_states(job: str) -> dict[str, str]:
    """{job or array-task id: Slurm state} from squeue, else sacct (the accounting
    database: finished jobs for good), else scontrol (finished jobs stay there for
    MinJobAge), else {}."""
    states = {}
    q = subprocess.run(["squeue", "-h", "-r", "-j", job, "-o", "%i %T"], capture_output=True,
                       text=True, timeout=30)
    for line in q.stdout.splitlines():
        jid, _, state = line.partition(" ")
        states[jid] = state.strip()
    if states:
        return states
    states = accounting_states(job)
    if states:
        return states
    s = subprocess.run(["scontrol", "-o", "show", "job", job], capture_output=True, text=True,
                       timeout=30)
    for line in s.stdout.splitlines():
        fields = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
        jid = fields.get("JobId", "")
        if fields.get("ArrayTaskId"):
            jid = f"{fields.get('ArrayJobId', jid)}_{fields['ArrayTaskId']}"
        states[jid] = fields.get("JobState", "?")
    return states


def accounting_states(job: str) -> dict[str, str]:
    """{job or array-task id: state} from sacct; {} where there is no accounting."""
    if shutil.which("sacct") is None:
        return {}
    try:
        a = subprocess.run(["sacct", "-n", "-X", "-P", "-j", job, "--format=JobID,State"],
                           capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        return {}
    if a.returncode != 0:
        return {}
    states = {}
    for line in a.stdout.splitlines():
        jid, _, state = line.partition("|")
        if jid:
            states[jid] = state.split()[0] if state.strip() else "?"
    return states


def accounting_lines(job: str) -> list[str]:
    """sacct's lines of a job (JobID, name, state, elapsed, CPU time, exit code, max RSS);
    [] without accounting."""
    if shutil.which("sacct") is None:
        return []
    a = subprocess.run(["sacct", "-j", job, "--format=JobID%18,JobName%14,State,Elapsed,"
                        "TotalCPU,ExitCode,MaxRSS"], capture_output=True, text=True, timeout=30)
    return a.stdout.splitlines() if a.returncode == 0 else []


def status_lines(root: Path | None = None, last: int = 3) -> list[str]:
    """The last submissions: each task's Slurm state beside its run's own status."""
    subs = submissions(root)[-last:]
    if not subs:
        return [f"no submissions below {(root or paths.RESULTS) / '.slurm'}"]
    lines = []
    for sub in subs:
        states = job_states(sub.array_job) if shutil.which("squeue") else {}
        lines.append(f"{sub.name} (submitted {sub.submitted_utc}): array {sub.array_job}"
                     + (f", report {sub.report_job} {job_states(sub.report_job).get(sub.report_job, '?')}"
                        if sub.report_job and shutil.which("squeue") else ""))
        for t in sub.tasks:
            state = states.get(f"{sub.array_job}_{t['index']}", "?")
            runs = (_run_statuses(t["scene"], t["engine"], t.get("level") or sub.level, root)
                    if t.get("level", sub.level) else shlex.join(t["argv"][3:]))
            lines.append(f"  task {t['index']:>3}  {state:<11} {t['engine']} {t['scene']}: {runs}")
        account = accounting_lines(sub.array_job)
        if account:
            lines.append("  sacct:")
            lines += [f"    {line}" for line in account]
    return lines


def _run_statuses(scene: str, engine: str, level: str, root: Path | None) -> str:
    """What the task's runs' own run.json files say, e.g. '1 complete, 3 missing'."""
    from .comparisons.collect import find_runs
    counts: dict[str, int] = {}
    for run in find_runs(level, [scene], root or paths.RESULTS, names_of_engines=(engine,)):
        counts[run.status] = counts.get(run.status, 0) + 1
    return ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))


def add_options(parser) -> None:
    """The --executor flags, the same on every command that can submit."""
    parser.add_argument("--executor", choices=("local", "slurm"), default="local",
                        help="local (default): here; slurm: one job-array task per run and "
                             "the report as a job after them")
    parser.add_argument("--partition", help="slurm: partition (default: the cluster's)")
    parser.add_argument("--account", help="slurm: account (default: the user's)")
    parser.add_argument("--time-limit-min", type=int, default=None,
                        help="slurm: time limit per task in minutes (default: 1.5 x the run's "
                             "last wall time + 5 min, or the level's default)")
    parser.add_argument("--sbatch-option", action="append", default=[], metavar="OPTION",
                        help="slurm: a further sbatch option, verbatim (repeatable)")
    parser.add_argument("--wait", action="store_true", help="slurm: wait for the report job")


#: where the [cluster] table is read from: $POWDERBENCH_CONFIG, else this file if it exists
CONFIG_FILE = Path.home() / ".config" / "powderbench" / "config.toml"


def config_path() -> Path | None:
    import os
    named = os.environ.get("POWDERBENCH_CONFIG")
    if named:
        return Path(named)
    return CONFIG_FILE if CONFIG_FILE.exists() else None


def cluster_config(path: Path | None = None) -> dict:
    """The [cluster] table of the config file (partition, account, time_limit_min,
    signal_lead_s, sbatch_options), validated; {} without a file. A bad entry is an error
    naming the key, its value, what is allowed and the unit."""
    import tomllib
    path = path or config_path()
    if path is None:
        return {}
    try:
        table = tomllib.loads(Path(path).read_text()).get("cluster", {})
    except (OSError, tomllib.TOMLDecodeError) as err:
        raise SlurmError(f"{path}: cannot read the config file: {err}") from None
    allowed = {"partition": str, "account": str, "time_limit_min": int, "signal_lead_s": int,
               "sbatch_options": list}
    for key, value in table.items():
        if key not in allowed:
            raise SlurmError(f"{path}: cluster.{key} = {value!r}: unknown key; allowed "
                             f"{', '.join(allowed)}")
        if not isinstance(value, allowed[key]) or isinstance(value, bool):
            raise SlurmError(f"{path}: cluster.{key} = {value!r}: allowed a {allowed[key].__name__}")
        if key in ("time_limit_min", "signal_lead_s") and value <= 0:
            unit = "min" if key == "time_limit_min" else "s"
            raise SlurmError(f"{path}: cluster.{key} = {value}: allowed > 0; unit {unit}")
    return table


def options_from(args) -> ClusterOptions:
    """The flags, over the config file's [cluster] table, over the cluster's defaults; a
    bad config file stops the command before anything is submitted (exit 2)."""
    try:
        conf = cluster_config()
    except SlurmError as err:
        print(f"ERROR --executor slurm: {err}", file=sys.stderr)
        raise SystemExit(2) from None
    return ClusterOptions(partition=args.partition or conf.get("partition"),
                          account=args.account or conf.get("account"),
                          time_limit_min=args.time_limit_min or conf.get("time_limit_min"),
                          signal_lead_s=conf.get("signal_lead_s", ClusterOptions.signal_lead_s),
                          extra=tuple(conf.get("sbatch_options", ())) + tuple(args.sbatch_option))


def submit_and_tell(tasks: list[Task], level: str, name: str, options: ClusterOptions,
                    report_argv: list[str] | None, wait: bool) -> int:
    """Submit, print what was submitted; with `wait`, exit 1 unless every task completed."""
    try:
        sub = submit(tasks, level, name, options, report_argv, wait=wait)
    except SlurmError as err:
        print(f"ERROR --executor slurm: {err}", file=sys.stderr)
        return 2
    print(f"submitted {len(tasks)} runs as array job {sub.array_job}, the report as job "
          f"{sub.report_job} (after the array); `powderbench status` shows them; "
          f"scripts and logs in {sub.folder}")
    if not wait:
        return 0
    bad = {k: v for k, v in job_states(sub.array_job).items() if v != "COMPLETED"}
    for k, v in sorted(bad.items()):
        print(f"task {k}: {v}", file=sys.stderr)
    return 1 if bad else 0


def python_argv(*args: str) -> list[str]:
    """`python -m powderbench.cli ...` with this interpreter (the venv's on a cluster too)."""
    return [sys.executable, "-m", "powderbench.cli", *args]
