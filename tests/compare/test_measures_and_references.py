"""Issue 6 metrics and references on synthetic series with known answers (pure Python)."""
import math

import numpy as np
import pandas as pd
import pytest

from powderbench.comparisons import metrics, references
from powderbench.scenes import load_scene


def test_eq41_fit_recovers_known_parameters():
    f = np.array([5.0, 10.0, 20.0, 40.0, 80.0, 160.0])
    a, b, c = 2e-3, 0.3, 12.0
    rng = np.random.default_rng(1)
    m = metrics.eq41(f, a, b, c) * (1 + 1e-4 * rng.standard_normal(f.size))
    fit = metrics.fit_eq41(f, m)
    assert fit.a == pytest.approx(a, rel=5e-3)
    assert fit.b == pytest.approx(b, abs=2e-3)
    assert fit.c == pytest.approx(c, rel=5e-3)
    assert fit.rms_relative_residual < 1e-3 and math.isfinite(fit.c_err)


def test_eq41_needs_three_frequencies():
    assert metrics.fit_eq41([10, 20], [1e-3, 2e-3]) is None
    exact = metrics.fit_eq41([10, 20, 40], metrics.eq41(np.array([10, 20, 40.0]), 1e-3, 0.5, 5.0))
    assert exact.c == pytest.approx(5.0, rel=1e-6) and math.isinf(exact.c_err)


def bed_series(freq=25.0, cycles=4.0, mean=0.03, amp=0.002, n=2001):
    t = np.linspace(0, cycles / freq, n)
    return pd.DataFrame({"t_s": t, "bed_height_m": mean + amp * np.sin(2 * np.pi * freq * t)})


def test_bed_height_over_whole_cycles_is_the_mean_with_rms_spread():
    bed = metrics.bed_height_over_cycles(bed_series(), 25.0)
    assert bed.cycles == 2                      # the 2 whole cycles of the second half
    assert bed.t_start_s == pytest.approx(2 / 25.0)
    assert "second half" in bed.rule
    assert bed.mean_m == pytest.approx(0.03, abs=1e-9)     # whole cycles: the sine averages out
    assert bed.std_m == pytest.approx(0.002 / math.sqrt(2), rel=1e-4)


def test_bed_height_uses_the_whole_cycles_of_the_second_half():
    bed = metrics.bed_height_over_cycles(bed_series(cycles=2.5), 25.0)
    # the second half is 1.25 cycles long: one whole cycle, ending at the last sample
    assert bed.cycles == 1 and bed.t_start_s == pytest.approx(1.5 / 25.0)


def test_bed_height_falls_back_to_the_whole_run_less_its_first_cycle():
    bed = metrics.bed_height_over_cycles(bed_series(cycles=1.6), 25.0)
    # the second half (0.8 cycles) holds no whole cycle: the whole run (1 cycle fits, kept)
    assert bed.cycles == 1 and "second half" not in bed.rule


def test_bed_height_short_run_uses_all_samples_and_says_so():
    bed = metrics.bed_height_over_cycles(bed_series(cycles=0.6), 25.0)
    assert bed.cycles == 0 and "shorter than one cycle" in bed.rule


def test_drained_fraction_and_mass_balance():
    t = np.linspace(0, 1, 11)
    dom = 0.05 - 0.01 * t
    ts = pd.DataFrame({"t_s": t, "mass_in_domain_kg": dom, "mass_out_kg": 0.01 * t})
    assert metrics.drained_fraction(ts) == pytest.approx(0.2)
    assert metrics.mass_balance_max(ts) == pytest.approx(0.0, abs=1e-15)
    ts.loc[5, "mass_out_kg"] += 5e-5
    assert metrics.mass_balance_max(ts) == pytest.approx(1e-3)


def test_beverloo_3d_by_hand():
    scene = load_scene("conical_hopper")
    ref = references.beverloo(scene)
    # 0.58 x (0.55 x 2500) x sqrt(9.81) x (0.024 - 1.5 x 0.003)^2.5
    hand = 0.58 * 1375.0 * math.sqrt(9.81) * (0.024 - 0.0045) ** 2.5
    assert ref.value == pytest.approx(hand, rel=1e-12) and ref.unit == "kg/s"
    assert ref.low < ref.value < ref.high
    assert ref.relative_difference(1.1 * hand) == pytest.approx(0.1)


def test_beverloo_slot_is_per_metre_of_depth():
    scene = load_scene("slot_hopper")
    ref = references.beverloo(scene)
    hand = 1.03 * 1375.0 * math.sqrt(9.81) * (0.018 - 0.0045) ** 1.5
    assert ref.value == pytest.approx(hand, rel=1e-12) and ref.unit == "kg/s/m"


def test_no_beverloo_for_the_closed_box():
    assert references.beverloo(load_scene("vibrated_bed")) is None


def test_gamma():
    assert references.gamma(1.25e-3, 25.0, 9.81) == pytest.approx(1.25e-3 * (50 * math.pi) ** 2 / 9.81)
