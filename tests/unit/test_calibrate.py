"""The C0 search of calibrate-c0 on a known monotone rate law (no solver)."""
import math


from powderbench.continuum.calibrate import bisect_c0


def rate_law(c0):
    # a smooth monotone stand-in for the solver: 5 g/s at C0 = 0 falling with C0
    return 5e-3 / (1 + 0.2 * c0)


def test_finds_the_c0_of_a_target_rate_within_tolerance():
    target = rate_law(7.5)
    best, trials = bisect_c0(rate_law, target, 0.5, 50.0, max_runs=12, rel_tol=0.01)
    assert abs(rate_law(best) - target) <= 0.01 * target
    assert len(trials) <= 12


def test_run_count_is_bounded():
    best, trials = bisect_c0(rate_law, rate_law(7.5), 0.5, 50.0, max_runs=4, rel_tol=1e-9)
    assert len(trials) == 4


def test_unbracketed_target_is_reported_not_guessed():
    best, trials = bisect_c0(rate_law, 10e-3, 0.5, 50.0, max_runs=6, rel_tol=0.01)
    assert best is None and len(trials) == 2


def test_failed_trial_stops_the_search():
    calls = []

    def flaky(c0):
        calls.append(c0)
        return None if len(calls) == 3 else rate_law(c0)

    best, trials = bisect_c0(flaky, rate_law(7.5), 0.5, 50.0, max_runs=10, rel_tol=1e-6)
    assert trials[-1].status == "no rate" and len(trials) == 3
    assert not math.isnan(best)


def test_interrupted_calibration_says_so_without_a_traceback(monkeypatch, capsys):
    """Ctrl-C / SIGTERM during calibrate-c0 (a chain of ~4 min runs) exits 130 with one
    line saying the finished trials are kept and the interrupted one resumes: the runner
    has recorded it 'interrupted' (session 3 saw a bare KeyboardInterrupt traceback)."""
    import signal

    import powderbench.continuum.calibrate as cal
    from powderbench import cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt("signal 15")

    monkeypatch.setattr(cal, "calibrate", interrupted)
    old = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    try:
        rc = cli.main(["calibrate-c0", "hall_alsi10mg", "--time-to-empty", "25"])
    finally:
        signal.signal(signal.SIGINT, old[0])
        signal.signal(signal.SIGTERM, old[1])
    assert rc == 130
    err = capsys.readouterr().err
    assert "interrupted (signal 15)" in err and "resumes" in err
