"""The diagnostic scripts' copy of v1912's particle-pressure terms (calibration/
particle_pressure.py) against its own definitions: pPrime is the alpha-derivative of the
pressure wherever g0 is smooth, and above alphaMinFriction (g0 constant at the cap) only
the capped g0prime keeps it so, while v1912's exceeds it by 2 (1 + e) g0' alpha^2 rho_s
(README, "One powder in both engines"). Central differences of step 1e-6: agreement to
1e-5 relative."""
import numpy as np
import pytest

from powderbench.calibration.particle_pressure import ParticlePressure

PP = ParticlePressure(rho_kg_m3=2500.0, e=0.8, alpha_max=0.62, alpha_min_friction=0.5, fr_Pa=0.05,
                      eta=2.0, p_exp=5.0, alpha_delta_min=0.05, capped=False)
H = 1e-6


def _slope(f, a):
    return (f(a + H) - f(a - H)) / (2 * H)


@pytest.mark.parametrize("a", [0.1, 0.3, 0.45, 0.49])
def test_below_the_cap_pprime_is_the_pressure_slope_either_way(a):
    for capped in (False, True):
        assert PP.lun_prime(a, capped) == pytest.approx(_slope(PP.lun, a), rel=1e-5)


@pytest.mark.parametrize("a", [0.52, 0.56, 0.6])
def test_above_the_cap_only_the_capped_g0prime_is_the_slope(a):
    slope = _slope(PP.lun, a)
    assert PP.lun_prime(a, capped=True) == pytest.approx(slope, rel=1e-5)
    extra = 2 * (1 + PP.e) * PP.g0prime(a, capped=False) * a ** 2 * PP.rho_kg_m3
    assert PP.lun_prime(a, capped=False) == pytest.approx(slope + extra, rel=1e-5)
    assert extra > 0.5 * slope      # the chutes' 2.4x at 0.56 (README) is no rounding
    # v1912 holds g0prime at its value at the cap (alpha clipped before the derivative)
    assert PP.g0prime(a, capped=False) == PP.g0prime(PP.alpha_min_friction, capped=False)


# below alphaMax - alphaDeltaMin (0.57): above it v1912 caps the pressure's denominator but
# not its derivative's numerator (JohnsonJacksonSchaefferFrictionalStress.C), as copied
@pytest.mark.parametrize("a", [0.51, 0.55, 0.565])
def test_frictional_prime_is_the_frictional_slope(a):
    assert PP.frictional_prime(a) == pytest.approx(_slope(PP.frictional, a), rel=1e-5)


def test_no_frictional_pressure_below_alpha_min_friction():
    assert PP.frictional(0.45) == 0.0 and PP.frictional_prime(0.45) == 0.0


def test_the_case_flag_picks_the_g0prime():
    capped = ParticlePressure(**{**PP.__dict__, "capped": True})
    assert capped.g0prime(0.55) == 0.0 and PP.g0prime(0.55) > 0.0
    assert np.isclose(capped.g0prime(0.4), PP.g0prime(0.4))
