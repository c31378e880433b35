"""Richardson extrapolation and the GCI (powderbench/tradeoff/gci.py) on analytic sequences:
f = f0 + C h^p recovers p and f0 exactly; oscillatory, divergent and far-from-asymptotic
sequences get their verdict and no extrapolated number."""
import math

import pytest

from powderbench.tradeoff.gci import FS, assess, observed_order


def exact(f0, c, p, hs):
    return [f0 + c * h ** p for h in hs]


@pytest.mark.parametrize("p", [1.0, 1.5, 2.0, 3.0])
@pytest.mark.parametrize("r", [1.5, 2.0])
@pytest.mark.parametrize("c", [0.01, -0.02])
def test_constant_ratio_recovers_order_and_limit(p, r, c):
    hs = [0.1, 0.1 / r, 0.1 / r ** 2]
    f0 = 2.5
    res = assess(hs, exact(f0, c, p, hs))
    assert res.verdict == "asymptotic", res.reason
    assert res.p == pytest.approx(p, abs=1e-9)
    assert res.extrapolated == pytest.approx(f0, abs=1e-9)
    assert res.r21 == pytest.approx(r) and res.r32 == pytest.approx(r)


def test_gci_formula_and_asymptotic_ratio():
    hs = [4e-3, 2e-3, 1e-3]
    f = exact(1.0, 0.5, 2.0, hs)         # f1 = 1.0000005, ...
    res = assess(hs, f)
    f1, f2 = sorted(zip(hs, f))[0][1], sorted(zip(hs, f))[1][1]
    e21 = (f1 - f2) / f1
    assert res.gci_fine == pytest.approx(FS * abs(e21) / (2.0 ** 2 - 1), rel=1e-9)
    # for an exact power law GCI_32 / (r^p GCI_21) = f1 / f2
    assert res.asymptotic_ratio == pytest.approx(f1 / f2, rel=1e-9)
    # the GCI bounds the true error of the finest rung
    assert abs(f1 - 1.0) / f1 <= res.gci_fine


def test_unequal_ratios_recover_order_and_limit():
    hs = [1.0e-3, 1.6e-3, 3.0e-3]        # r21 = 1.6, r32 = 1.875
    res = assess(hs, exact(7.0, 3.0, 1.7, hs))
    assert res.verdict == "asymptotic", res.reason
    assert res.p == pytest.approx(1.7, abs=1e-9)
    assert res.extrapolated == pytest.approx(7.0, abs=1e-9)


def test_order_of_rungs_does_not_matter():
    hs = [0.04, 0.02, 0.01]
    f = exact(1.0, 0.1, 2.0, hs)
    a, b = assess(hs, f), assess(hs[::-1], f[::-1])
    assert a.p == pytest.approx(b.p) and a.extrapolated == pytest.approx(b.extrapolated)


def test_oscillatory_has_no_number():
    res = assess([0.04, 0.02, 0.01], [1.10, 0.95, 1.02])
    assert res.verdict == "oscillatory"
    assert res.p is None and res.extrapolated is None and res.gci_fine is None
    assert not res.has_estimate
    # the band the rungs span, (1.10 - 0.95) / 1.02 = 14.7% of the finest (hand arithmetic)
    assert "span 14.7% of the finest value" in res.reason


def test_divergent_has_no_number():
    # differences grow on refinement: 0.01 then 0.05
    res = assess([0.04, 0.02, 0.01], [1.00, 1.01, 1.06])
    assert res.verdict == "divergent"
    assert res.p is None and res.extrapolated is None and res.gci_fine is None


def test_far_from_asymptotic_range_gives_order_but_no_number():
    # a power law, but the coarse rung is 85% off: GCI_32 / (r^p GCI_21) = f1/f2 = 0.85
    hs = [1.0, 0.5, 0.25]
    res = assess(hs, exact(1.0, 1.0, 2.0, hs))
    assert res.verdict == "not asymptotic"
    assert res.p == pytest.approx(2.0, abs=1e-9)
    assert res.extrapolated is None and res.gci_fine is None
    assert "GCI_32" in res.reason


def test_implausible_order_is_not_asymptotic():
    hs = [0.04, 0.02, 0.01]
    res = assess(hs, exact(1.0, 1e-3, 6.0, [h * 10 for h in hs]))
    assert res.verdict == "not asymptotic" and "order" in res.reason


def test_identical_rungs_are_converged_and_missing_values_insufficient():
    assert assess([3, 2, 1], [0.5, 0.5, 0.5]).verdict == "converged"
    res = assess([3, 2, 1], [0.5, math.nan, 0.4])
    assert res.verdict == "insufficient" and res.extrapolated is None


def test_observed_order_closed_form():
    assert observed_order(0.25, 1.0, 2.0, 2.0) == pytest.approx(2.0)
