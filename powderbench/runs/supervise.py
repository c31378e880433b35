"""Supervising a solver process, one way for every engine: started in a session of its
own (so mpirun and its ranks are stopped together), watched for progress, its memory
sampled, stopped by a watchdog when it falls silent, and stopped with the caller when
the caller is interrupted. A run directory is held by one process at a time.

Supervision decides nothing about a result (the code hash leaves this module out,
runs/provenance.py): it starts, watches and stops what the engine wrote.
"""
from __future__ import annotations

import fcntl
import math
import os
import resource
import signal
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

#: a solver that shows no progress for this long (wall clock) is stopped and its run
#: recorded "failed" with its last lines: every engine prints at least every 1/100 of a run
WATCHDOG_S = 300.0
#: how long a stopped process group has between SIGTERM and SIGKILL (LIGGGHTS writes a
#: restart file on SIGTERM)
STOP_GRACE_S = 10.0


class RunLocked(Exception):
    """Another process holds this run directory (not a RuntimeError: engines record those
    as failed runs, and this run is somebody else's)."""


@dataclass
class Outcome:
    returncode: int
    stalled: bool          # stopped by the watchdog
    cpu_s: float           # user + system CPU of the process tree, its ranks included
    peak_memory_MiB: float  # sum over the tree of each process's peak resident memory


# --------------------------------------------------------------------- process tree
def descendants(pid: int) -> list[int]:
    """`pid` and every process below it, from /proc."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(entry))
        except (OSError, IndexError, ValueError):
            continue
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(children.get(p, []))
    return out


def peak_rss_MiB(pids: list[int]) -> float:
    """Sum over the processes of their peak resident memory so far (VmHWM): with MPI,
    the ranks together."""
    total = 0.0
    for p in pids:
        try:
            with open(f"/proc/{p}/status") as f:
                for line in f:
                    if line.startswith("VmHWM:"):
                        total += int(line.split()[1]) / 1024.0
                        break
        except OSError:
            continue
    return total


def stop_group(proc: subprocess.Popen, grace_s: float = STOP_GRACE_S) -> None:
    """SIGTERM to the process's whole session, SIGKILL after `grace_s`, and wait: killing
    mpirun alone can leave its ranks running."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except OSError:
        pass
    try:
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        proc.wait()


def _die_with_parent() -> None:
    """In the child before exec: SIGTERM when the process that started it dies, even by
    SIGKILL (Linux prctl PR_SET_PDEATHSIG), so that no solver outlives its supervisor.
    The signal goes with the thread that forked; run() blocks in that thread until the
    solver ends."""
    if _PRCTL is not None:
        _PRCTL(_PR_SET_PDEATHSIG, signal.SIGTERM)


def _libc_prctl():
    try:
        import ctypes
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


_PR_SET_PDEATHSIG = 1
#: resolved once, here: the child between fork and exec only calls it
_PRCTL = _libc_prctl() if sys.platform.startswith("linux") else None


def run(cmd: list[str], cwd: Path, log_path: Path, *, append: bool = False,
        on_tick: Callable[[], object] | None = None, tick_s: float = 0.5,
        watchdog_s: float | None = None) -> Outcome:
    """Run `cmd` in `cwd` with its output in `log_path`; every `tick_s` sample its memory
    and call `on_tick`. Progress is whatever `on_tick` returns (None: the sizes of the log
    and of the files directly in `cwd`, so that a solver printing rarely but writing its own
    outputs, e.g. the part DEM's left.txt between thermo lines minutes apart, is alive):
    when it has not changed for `watchdog_s` (default WATCHDOG_S) the process group is stopped and the
    outcome says `stalled`. An exception in the caller (Ctrl-C, SIGTERM turned into
    KeyboardInterrupt) stops the group and propagates."""
    watchdog_s = WATCHDOG_S if watchdog_s is None else watchdog_s
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    peak, stalled = 0.0, False
    with open(log_path, "a" if append else "w") as log:
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True,
                                preexec_fn=_die_with_parent)
        marker, changed = object(), time.monotonic()
        try:
            while proc.poll() is None:
                peak = max(peak, peak_rss_MiB(descendants(proc.pid)))
                ticked = on_tick() if on_tick else None
                now_marker = ticked if ticked is not None else _written(cwd, log_path)
                if now_marker != marker:
                    marker, changed = now_marker, time.monotonic()
                elif time.monotonic() - changed > watchdog_s:
                    stalled = True
                    stop_group(proc)
                    break
                time.sleep(tick_s)
        except BaseException:
            stop_group(proc)
            raise
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return Outcome(proc.returncode if not stalled else -9, stalled, cpu, peak)


def _size(path: Path) -> int:
    try:
        return path.stat().st_size
    except OSError:
        return 0


def _written(cwd: Path, log_path: Path) -> tuple[int, int]:
    """The log's size and the total size of the regular files directly in `cwd`."""
    try:
        files = sum(_size(p) for p in Path(cwd).iterdir() if p.is_file())
    except OSError:
        files = 0
    return _size(log_path), files


#: powderbench commands started by run_child and not yet ended
_CHILDREN: set = set()


def run_child(cmd: list[str], cwd: Path, capture: bool = False,
              grace_s: float = 60.0) -> tuple[int, str]:
    """A powderbench command run by another (a study running its cases): (exit code, its
    output when `capture`). It shares the caller's process group, so Ctrl-C reaches it
    as it reaches the caller; when the caller is interrupted otherwise (SIGTERM) the
    child is asked to stop (SIGTERM, which a run records as "interrupted") and given
    `grace_s` before SIGKILL (subprocess.run would SIGKILL it at once, orphaning its
    solver's record)."""
    proc = subprocess.Popen(cmd, cwd=cwd, text=True,
                            stdout=subprocess.PIPE if capture else None,
                            stderr=subprocess.STDOUT if capture else None)
    _CHILDREN.add(proc)
    try:
        out, _ = proc.communicate()
    except BaseException:
        stop_processes([proc], grace_s)
        raise
    finally:
        _CHILDREN.discard(proc)
    return proc.returncode, out or ""


def stop_children(grace_s: float = 60.0) -> None:
    """Stop every child run_child started in any thread (a caller's worker threads see no
    KeyboardInterrupt: the main thread calls this)."""
    stop_processes(list(_CHILDREN), grace_s)


def stop_processes(procs: list[subprocess.Popen], grace_s: float, settle_s: float = 0.0) -> None:
    """Stop child commands so that each records itself: `settle_s` for those a Ctrl-C has
    reached already to end on their own, then SIGTERM to the rest, SIGKILL after `grace_s`."""
    deadline = time.monotonic() + settle_s
    for proc in procs:
        try:
            proc.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
    for proc in procs:
        try:
            proc.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


# ------------------------------------------------------------------- the directory
@contextmanager
def run_lock(directory: Path) -> Iterator[None]:
    """Hold `directory` for this process (flock on directory/.lock); RunLocked when
    another process holds it. The lock goes with the process, so a killed run never
    leaves a stale lock."""
    directory.mkdir(parents=True, exist_ok=True)
    lock = open(directory / ".lock", "w")
    try:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise RunLocked(f"{directory}: another powderbench run holds this run directory; "
                            "wait for it or stop it") from None
        yield
    finally:
        lock.close()


@contextmanager
def sigterm_interrupts() -> Iterator[None]:
    """SIGTERM (`kill`, Slurm's time limit) raises KeyboardInterrupt, as Ctrl-C does, so
    that a run ends "interrupted" and resumable. Only the main thread can take signals;
    elsewhere this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_term(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    old = signal.signal(signal.SIGTERM, on_term)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


# ------------------------------------------------------------------------- progress
class Progress:
    """One refreshed line on a terminal, or a line every `every_s` seconds when the
    output is not a terminal (CI and Slurm logs)."""

    def __init__(self, label: str, enabled: bool = True, every_s: float = 20.0):
        self.label, self.enabled, self.every_s = label, enabled, every_s
        self.tty = sys.stderr.isatty()
        self.last = 0.0
        self.shown = False

    def show(self, text: str, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self.last < (1.0 if self.tty else self.every_s):
            return
        self.last, self.shown = now, True
        line = f"[{self.label}] {text}"
        sys.stderr.write(("\r" + line[:160].ljust(160)) if self.tty else line + "\n")
        sys.stderr.flush()

    def done(self, text: str) -> None:
        if self.enabled:
            sys.stderr.write(("\r" if self.tty else "") + f"[{self.label}] {text}".ljust(80) + "\n")
            sys.stderr.flush()
            self.shown = False

    def close(self) -> None:
        if self.enabled and self.tty and self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()
        self.shown = False


def eta_text(done: float, total: float, elapsed_s: float) -> str:
    """Time left at the rate so far, as 1h02m or 3m05s; '?' before any progress."""
    rate = done / elapsed_s if elapsed_s > 0 else 0.0
    return duration_text((total - done) / rate if rate > 0 else math.inf)


def duration_text(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(max(0.0, s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"
