"""The DEM seed spread (comparisons/seeds.py): members are found by their variant names
(`[<case>_]seed_<N>`, as `powderbench run --seed` names them), and a case with rates 10,
11 and 12 over its three members has min 10, max 12 and a relative standard deviation of
1/11 (sample standard deviation 1 over the mean 11)."""
import math

import pandas as pd

from powderbench.comparisons import seeds


def test_member_names_round_trip():
    assert seeds.member_of(seeds.variant("", 49979687)) == ("", 49979687)
    assert seeds.member_of(seeds.variant("frequency_Hz_20.1", 86028121)) == ("frequency_Hz_20.1", 86028121)
    assert seeds.member_of("frequency_Hz_20.1") is None


def test_spread_over_members():
    rows = [{"scene": "s", "engine": "dem", "level": "standard", "status": "complete",
             "variant": v, "rate": r, "bed_mean_m": math.nan}
            for v, r in (("", 10.0), (seeds.variant("", seeds.EXTRA_SEEDS[0]), 11.0),
                         (seeds.variant("", seeds.EXTRA_SEEDS[1]), 12.0))]
    rows.append({"scene": "s", "engine": "continuum", "level": "standard", "status": "complete",
                 "variant": "", "rate": 20.0, "bed_mean_m": math.nan})
    out = seeds.annotate(pd.DataFrame(rows))
    own = out[(out.engine == "dem") & (out.variant == "")].iloc[0]
    assert own.seed_members == 3 and own.seed_min == 10.0 and own.seed_max == 12.0
    assert math.isclose(own.seed_sd_rel, 1 / 11)
    assert out[out.engine == "continuum"].seed_members.isna().all()
