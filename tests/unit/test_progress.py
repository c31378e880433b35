"""The progress line of a batch (powderbench/progress.py)."""
from powderbench.progress import Tally


def test_counts_and_time_left_from_the_finished_runs():
    t = Tally(5, workers=2)
    for _ in range(3):
        t.started()
    line = t.finished(120.0)      # 1 done, 2 running, 2 left
    assert line.startswith("1 done, 2 running, 2 left")
    # (2 left + half of 2 running) x 120 s / 2 workers = 180 s
    assert "about 3:00 left (mean 2:00 a run, 2 at a time)" in line
    for _ in range(2):
        t.started()
    for _ in range(4):
        line = t.finished(120.0)
    assert line.startswith("5 done, 0 running, 0 left") and "about" not in line
