"""Richardson extrapolation and Roache's grid convergence index on three rungs.

Notation of Celik et al. (2008, J. Fluids Eng. 130, 078001), which follows Roache (1994):
rung 1 is the finest, 3 the coarsest; h1 < h2 < h3, r21 = h2/h1, r32 = h3/h2;
eps21 = f2 - f1, eps32 = f3 - f2.

- observed order: p = ln(eps32/eps21) / ln r for a constant ratio r; for unequal ratios
  the root of p ln r21 = ln|eps32/eps21| + q(p), q(p) = ln((r21^p - s)/(r32^p - s)),
  s = sign(eps32/eps21);
- extrapolated value: f_ext = f1 + (f1 - f2)/(r21^p - 1);
- GCI_fine = Fs |e21| / (r21^p - 1), e21 = (f1 - f2)/f1, Fs = 1.25 (three rungs);
  GCI_coarse (GCI_32) likewise from rungs 2 and 3;
- asymptotic range: GCI_32 / (r21^p GCI_21) close to 1 (Roache).

The verdict says when the numbers are meaningful; only "asymptotic" carries an
extrapolated value and a GCI. Oscillatory (eps21 and eps32 of opposite sign) and divergent
(|eps21| >= |eps32|: differences not shrinking) ladders have no observed order at all;
"not asymptotic" ladders converge monotonically but with an implausible order or a GCI
ratio away from 1, so their extrapolation would be a guess.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

FS = 1.25                  # Roache's factor of safety for three or more grids
ASYMPTOTIC_TOLERANCE = 0.1  # |GCI_32 / (r21^p GCI_21) - 1| within this is "asymptotic"
ORDER_RANGE = (0.5, 4.0)    # observed orders outside: not trusted as asymptotic
VERDICTS = ("asymptotic", "not asymptotic", "oscillatory", "divergent", "converged",
            "insufficient")


@dataclass(frozen=True)
class Convergence:
    h: tuple[float, float, float]           # finest first: h1, h2, h3
    f: tuple[float, float, float]           # f1, f2, f3
    r21: float
    r32: float
    verdict: str
    reason: str
    p: float | None = None                  # observed order
    extrapolated: float | None = None       # only when verdict == "asymptotic" (or converged)
    gci_fine: float | None = None           # relative, GCI_21
    gci_coarse: float | None = None         # relative, GCI_32
    asymptotic_ratio: float | None = None   # GCI_32 / (r21^p GCI_21)
    e21: float | None = None                # relative change finest vs middle: (f1 - f2)/f1
    notes: list[str] = field(default_factory=list)

    @property
    def has_estimate(self) -> bool:
        return self.extrapolated is not None


def observed_order(eps21: float, eps32: float, r21: float, r32: float) -> float | None:
    """p from the three-rung differences (monotone sequences: eps32/eps21 > 1 when
    converging). Closed form for r21 == r32, otherwise the root of Celik's equation."""
    ratio = eps32 / eps21
    if not math.isfinite(ratio) or ratio == 0:
        return None
    if abs(r21 - r32) <= 1e-12 * r21:
        return math.log(abs(ratio)) / math.log(r21)
    s = 1.0 if ratio > 0 else -1.0

    def g(p: float) -> float:
        a, b = r21 ** p - s, r32 ** p - s
        if a <= 0 or b <= 0:
            return math.nan
        return p * math.log(r21) - math.log(abs(ratio)) - math.log(a / b)

    # fixed point from q = 0 (Celik's iteration), then polish by bisection if it stalls
    p = math.log(abs(ratio)) / math.log(r21)
    for _ in range(200):
        a, b = r21 ** p - s, r32 ** p - s
        if a <= 0 or b <= 0:
            break
        new = abs(math.log(abs(ratio)) + math.log(a / b)) / math.log(r21)
        if abs(new - p) < 1e-14 * max(1.0, abs(p)):
            return new
        p = new
    lo, hi = 1e-6, 50.0
    glo, ghi = g(lo), g(hi)
    if not (math.isfinite(glo) and math.isfinite(ghi)) or glo * ghi > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        gm = g(mid)
        if not math.isfinite(gm):
            return None
        if glo * gm <= 0:
            hi, ghi = mid, gm
        else:
            lo, glo = mid, gm
    return 0.5 * (lo + hi)


def assess(h, f, fs: float = FS, tolerance: float = ASYMPTOTIC_TOLERANCE,
           order_range: tuple[float, float] = ORDER_RANGE) -> Convergence:
    """The convergence of three rungs; `h` and `f` in any order of h (sorted here)."""
    pairs = sorted(zip(h, f), key=lambda x: x[0])
    if len(pairs) != 3:
        raise ValueError(f"assess needs exactly three rungs, got {len(pairs)}")
    (h1, f1), (h2, f2), (h3, f3) = pairs
    hs, fs_ = (h1, h2, h3), (f1, f2, f3)
    if not all(math.isfinite(x) for x in hs + fs_) or min(hs) <= 0 or len(set(hs)) < 3:
        return Convergence(hs, fs_, math.nan, math.nan, "insufficient",
                           "a rung's value is missing (not finite) or two rungs share h")
    r21, r32 = h2 / h1, h3 / h2
    eps21, eps32 = f2 - f1, f3 - f2
    scale = max(abs(f1), abs(f2), abs(f3), 1e-300)
    if abs(eps21) <= 1e-14 * scale and abs(eps32) <= 1e-14 * scale:
        return Convergence(hs, fs_, r21, r32, "converged", "the three rungs agree to round-off",
                           extrapolated=f1, gci_fine=0.0, gci_coarse=0.0, e21=0.0)
    e21 = (f1 - f2) / f1 if f1 != 0 else math.nan
    if abs(eps21) <= 1e-14 * scale:
        return Convergence(hs, fs_, r21, r32, "not asymptotic",
                           "the two finest rungs agree but the coarsest differs: no order",
                           e21=e21)
    ratio = eps21 / eps32 if eps32 != 0 else math.inf
    if ratio < 0:
        # no order, but the band the rungs span bounds the ladder's uncertainty (Celik et
        # al. 2008 report oscillatory convergence this way); it is not an extrapolation
        spread = (max(fs_) - min(fs_)) / abs(f1) if f1 != 0 else math.nan
        return Convergence(hs, fs_, r21, r32, "oscillatory",
                           f"the differences change sign (f2 - f1 = {eps21:.4g}, f3 - f2 = "
                           f"{eps32:.4g}): no observed order; the three rungs span "
                           f"{100 * spread:.3g}% of the finest value", e21=e21)
    if ratio >= 1:
        return Convergence(hs, fs_, r21, r32, "divergent",
                           f"the differences do not shrink on refinement (|f2 - f1| = "
                           f"{abs(eps21):.4g} >= |f3 - f2| = {abs(eps32):.4g})", e21=e21)
    p = observed_order(eps21, eps32, r21, r32)
    if p is None or not math.isfinite(p) or p <= 0:
        return Convergence(hs, fs_, r21, r32, "not asymptotic",
                           "no positive observed order solves the three-rung equation", e21=e21)
    denom21, denom32 = r21 ** p - 1.0, r32 ** p - 1.0
    gci21 = fs * abs(e21) / denom21 if math.isfinite(e21) else math.nan
    e32 = (f2 - f3) / f2 if f2 != 0 else math.nan
    gci32 = fs * abs(e32) / denom32 if math.isfinite(e32) else math.nan
    asym = gci32 / (r21 ** p * gci21) if gci21 and math.isfinite(gci21) else math.nan
    extrap = f1 + (f1 - f2) / denom21
    lo, hi = order_range
    problems = []
    if not lo <= p <= hi:
        problems.append(f"observed order p = {p:.3g} outside the plausible range {lo:g}-{hi:g}")
    if not (math.isfinite(asym) and abs(asym - 1.0) <= tolerance):
        problems.append(f"GCI_32 / (r21^p GCI_21) = {asym:.3g}, not within {tolerance:g} of 1")
    if problems:
        return Convergence(hs, fs_, r21, r32, "not asymptotic", "; ".join(problems), p=p,
                           gci_fine=None, gci_coarse=None, asymptotic_ratio=asym, e21=e21)
    return Convergence(hs, fs_, r21, r32, "asymptotic",
                       f"monotone, p = {p:.3g}, GCI ratio {asym:.3g}", p=p, extrapolated=extrap,
                       gci_fine=gci21, gci_coarse=gci32, asymptotic_ratio=asym, e21=e21)
