"""The one progress line of a batch of runs (sweep, tradeoff, stress): how many are done,
running and left, and an estimate of the time left from the finished ones."""
from __future__ import annotations

import threading
import time


class Tally:
    def __init__(self, total: int, workers: int = 1):
        self.total, self.workers = total, max(1, workers)
        self.running = self.done = 0
        self.seconds: list[float] = []
        self._lock = threading.Lock()
        self._t0 = time.monotonic()

    def started(self) -> None:
        with self._lock:
            self.running += 1

    def finished(self, seconds: float) -> str:
        """Count one run as finished; the line to print."""
        with self._lock:
            self.running = max(0, self.running - 1)
            self.done += 1
            self.seconds.append(seconds)
            return self.line()

    def line(self) -> str:
        left = self.total - self.done - self.running
        text = f"{self.done} done, {self.running} running, {left} left"
        if self.seconds and (left or self.running):
            mean = sum(self.seconds) / len(self.seconds)
            # the running ones are taken as half-way through, on average
            eta = (left + 0.5 * self.running) * mean / max(1, min(self.workers, left + self.running))
            text += f"; about {_clock(eta)} left (mean {_clock(mean)} a run, {self.workers} at a time)"
        return text + f"; {_clock(time.monotonic() - self._t0)} so far"


def _clock(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"
