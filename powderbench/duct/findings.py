"""What the duct study's runs say of the paper's seven findings (targets.md, section 4).

Every measure is over the whole domain (Eq 24, metrics.whole_domain): the maximum mass flow
(Eq 39 as metrics.max_mass_flow: the duct's rate falls with the head, so the steepest fit
over a fifth of the fill, which does not depend on how long a run lasts), the Eq 40 time
to empty (1% of the fill), the share left at the end, and the last stage: the time from
10% to 1% of the fill against what the flow just before it (30% to 10% of the fill) would
take for that 0.09 m0 (1: no slower; a liquid's head-driven drain gives 2.1; a run that
ends first is measured over the part it reached, when that is more than half of the
stage). A
drain that arrests (the DEM records an arch: nothing left the orifice for a while) above
10% of the fill has no last stage (finding 1: not the paper's slow tail), and its powder
is trapped: manipulation removes it if the precessed drain gets below 10% (finding 2). A
finding is tested only where its runs are complete and current; otherwise its row says
what is missing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..comparisons import metrics
from ..comparisons.metrics import fit_eq41
from ..geometry import wavy_duct_heights_m
from .state import duct_state, fullest_corner_share
from ..scenes import scene_hash
from .study import Case, Study, cases, run_of

#: a difference counts (a rate or time "changes") beyond this relative amount
CHANGE = 0.05
#: the last stage counts as slowed when it takes this many times the time the flow before it
#: (30% to 10% of the fill) would: a Torricelli drain (rate ~ sqrt(m), a liquid's) gives 2.1,
#: a constant-rate (Beverloo) drain 1, so above 3 the tail is slower than the head explains
SLOWED = 3.0
#: a drain cut short extrapolates its last stage at the rate of this last share of its time in it
FINAL_WINDOW = 0.1
#: d ln m / d ln f below this at the highest frequency: the flow has plateaued (Eq 41)
PLATEAU_SLOPE = 0.1
#: a rate below this share of the widest separation's is "nothing flows"
NO_FLOW = 0.01
#: the no-flow law's two parameters decide only with two degrees of freedom left
MIN_FIT_GAPS = 4

PAPER = {
    1: "corners of the hopper trap powder and slow the last stage",
    2: "manipulation removes the trapped powder",
    3: "the maximum mass flow is set by vibration (RMS wall velocity), not by manipulation",
    4: "the mass flow plateaus at high frequency (Eq 41)",
    5: "a minimum time to empty at a cone angle of 5-10 deg, for omega 0.1 and 1 rad/s",
    6: "omega above about 0.1 rad/s raises the time to empty",
    7: "below some wall separation nothing flows",
}


#: why a finding reads "no" where it does (by finding and engine): the mechanism the
#: README's duct-study section measures, and the command or row that shows it
WHY_NOT = {
    (1, "dem"): "the DEM's spheres, 4.8 across the 2 mm gap at 12 times the powder's size, "
                "arch and stop above 10% of the fill: a reduction of the set-up",
    (2, "continuum"): "precession piles the powder into one corner of the square hopper "
                      "(finding 5's corner shares), which drains last",
    (2, "dem"): "unvibrated, the reduced spheres arch whether precessed or not",
    (3, "continuum"): "the walls' heat flux (Eq 28-30) heats and packs the powder in the duct "
                      "and raises its kinetic-theory viscosity, where the paper's vibration "
                      "fluidises it (scripts/duct-state.py --sweep 1: the duct's solids "
                      "fraction and Theta)",
    (3, "dem"): "the shaken duct slows the spheres a little; why is not measured",
    (4, "continuum"): "at a fixed amplitude the wall speed grows with f, and the wall's heat flux "
                      "heats the duct's powder about as its square: a hotter, more dilute powder "
                      "carries less and nothing in the model arrests the dilution "
                      "(scripts/duct-state.py --sweep 3)",
    (5, "continuum"): "precession piles the powder into one hopper corner (this row's corner "
                      "shares), which drains last; still, the four corners drain alike",
    (6, "continuum"): "the paper's mechanism, Eq 38's centrifugal term, is at most this row's "
                      "share of g here; the rates differ in how far gravity's azimuth turns over "
                      "the drain, and why the faster turn leaves less is not measured",
}
#: why a finding's sweep was left out (the issue allows sweeps 4 and 5 so)
LEFT_OUT = {
    7: "sweep 4 (1.5 to 0.5 mm) not run: its duct cells shrink with the gap, and the sittings "
       "went to the required sweeps 1-3; `powderbench duct-study --run --sweep 4` runs it",
}


def why(number: int, by_engine: dict) -> str:
    """The WHY_NOT of each engine whose verdict is no, and a left-out sweep's reason."""
    parts = [f"{engine}: {WHY_NOT[(number, engine)]}" for engine, (_, verdict) in by_engine.items()
             if verdict is not None and not verdict and (number, engine) in WHY_NOT]
    if number in LEFT_OUT and all(v is None for _, v in by_engine.values()):
        parts.append(LEFT_OUT[number])
    return "; ".join(parts)


@dataclass
class Measured:
    case: Case
    status: str                # complete, missing, stale, failed, ...
    origin: str
    m0_kg: float = math.nan
    rate_kg_s: float = math.nan
    rate_method: str = ""                    # metrics.Rate.method: max_flow, or eq39 (slow)
    time_to_empty_s: float = math.nan
    left_share: float = math.nan
    last_stage_ratio: float = math.nan
    last_stage_end_share: float = math.nan   # 0.01, or the share left where the run ended first
    # a run that ended first: a lower bound of the ratio its whole last stage will have
    # (_last_stage_bound)
    last_stage_bound: float = math.nan
    left_in_hopper_share: float = math.nan   # of the mass left at the end, the hopper's
    simulated_s: float = math.nan
    cpu_s: float = math.nan
    arrested_s: float = math.nan             # the DEM's arrested flow (an arch): when it stopped
    ts: object = None
    stale: str = ""                          # why the stored run is not current ('' when it is)

    @property
    def trapped(self) -> bool:
        """The flow stopped (arrested) before the last stage: the rest is held, not draining."""
        return math.isfinite(self.arrested_s) and self.left_share > 0.10

    @property
    def ok(self) -> bool:
        return self.status == "complete"


def measure(case: Case) -> Measured:
    run, origin, stale = run_of(case)
    status = "stale" if (stale and run.status == "complete") else run.status
    out = Measured(case, status, origin, stale=stale)
    if status != "complete" or run.ts is None:
        return out
    ts = run.ts
    col = "mass_in_domain_kg"
    m = ts[col].to_numpy()
    out.m0_kg, out.left_share = float(m[0]), float(m[-1] / m[0])
    if "mass_in_hopper_kg" in ts and ts.mass_in_hopper_kg.notna().iloc[-1] and m[-1] > 0:
        out.left_in_hopper_share = float(ts.mass_in_hopper_kg.iloc[-1] / m[-1])
    rate = metrics.max_mass_flow(ts, col)
    out.rate_kg_s = rate.rate_kg_s if rate else math.nan
    out.rate_method = rate.method if rate else ""
    out.time_to_empty_s = metrics.time_to_empty_s(ts, 0.01, col)
    t30, t10 = (metrics.time_to_empty_s(ts, share, col) for share in (0.30, 0.10))
    if math.isfinite(t10) and t10 > t30:
        before_kg_s = 0.20 * out.m0_kg / (t10 - t30)
        emptied = math.isfinite(out.time_to_empty_s)
        end = out.time_to_empty_s if emptied else float(ts.t_s.iloc[-1])
        out.last_stage_end_share = 0.01 if emptied else out.left_share
        moved_kg = (0.10 - out.last_stage_end_share) * out.m0_kg
        if moved_kg > 0:
            out.last_stage_ratio = (end - t10) / (moved_kg / before_kg_s)
    out.simulated_s, out.cpu_s, out.ts = float(run.record.simulated_s), float(run.record.cpu_s), ts
    arrested = (run.record.extra or {}).get("arrested")
    if arrested:
        out.arrested_s = float(arrested["t_s"])
    if math.isfinite(t10) and t10 > t30 and not math.isfinite(out.time_to_empty_s):
        out.last_stage_bound = _last_stage_bound(ts, col, out, t10, before_kg_s)
    return out


def _last_stage_bound(ts, col: str, out: Measured, t10: float, before_kg_s: float) -> float:
    """A lower bound of a cut-short drain's whole last-stage ratio: the time it spent in the
    stage plus what is left to 1% at its final rate (the flow over the last FINAL_WINDOW of
    that time), over what the whole 9% would take at the flow before it. A bound as long as
    the flow does not speed up again (a drain's rate falls with its head); an arrested drain
    (an arch) has no final rate: infinite."""
    t, m = ts.t_s.to_numpy(), ts[col].to_numpy()
    end = float(t[-1])
    whole_stage_s = 0.09 * out.m0_kg / before_kg_s
    if math.isfinite(out.arrested_s):
        return math.inf
    window = FINAL_WINDOW * (end - t10)
    final_kg_s = (float(np.interp(end - window, t, m)) - float(m[-1])) / window if window > 0 else 0.0
    left_kg = (out.left_share - 0.01) * out.m0_kg
    if final_kg_s <= 0:
        return math.inf
    return (end - t10 + left_kg / final_kg_s) / whole_stage_s


def measure_all(study: Study) -> list[Measured]:
    return [measure(c) for c in cases(study)]


def _pick(measured: list[Measured], sweep_start: str, name: str, engine: str) -> Measured | None:
    return next((m for m in measured if m.case.sweep.startswith(sweep_start) and m.case.name == name
                 and m.case.engine == engine), None)


def _t(m: Measured | None) -> str:
    if m is None or not m.ok:
        return f"({m.status if m else 'missing'})"
    if math.isfinite(m.time_to_empty_s):
        return f"{m.time_to_empty_s:.3g} s"
    return f"> {m.simulated_s:.3g} s ({100 * m.left_share:.2g}% left)"


def _rate(m: Measured | None) -> str:
    if m is None or not m.ok or not math.isfinite(m.rate_kg_s):
        return f"({m.status if m else 'missing'})" if (m is None or not m.ok) else "–"
    # *: drained under a fifth of the fill, so Eq 39's window, not the maximum flow
    return f"{1e3 * m.rate_kg_s:.3g} g/s" + ("*" if m.rate_method == "eq39" else "")


def _drain_key(m: Measured) -> tuple[bool, float]:
    """Ranks drains, lower is better: an emptied run before any that was not, emptied runs
    by their Eq 40 time, the others by the share of the fill left at their end (runs that
    all stop at simulated_time_s would tie on a time none of them reached)."""
    emptied = math.isfinite(m.time_to_empty_s)
    return (not emptied, m.time_to_empty_s if emptied else m.left_share)


def _better(a: Measured, b: Measured) -> bool:
    """Whether drain a beats drain b by more than CHANGE (see _drain_key)."""
    (a_out, a_value), (b_out, b_value) = _drain_key(a), _drain_key(b)
    if a_out != b_out:
        return b_out
    return a_value < (1 - CHANGE) * b_value


@dataclass
class Finding:
    number: int
    paper: str
    by_engine: dict             # engine -> (measured text, reproduced: True/False/None)


def _vibration_manipulation(measured, engine):
    names = ("vibrated, precessed", "vibrated, still", "not vibrated, precessed", "not vibrated, still")
    runs = [_pick(measured, "vibration and manipulation", n, engine) for n in names]
    return dict(zip(("vp", "vs", "np", "ns"), runs))


def _corners(runs) -> str:
    """Why precession can leave more: the share of the hopper's powder in its fullest corner
    at the end (25%: the four alike), for the runs whose fields are in results/."""
    shares = [(m.case.name, fullest_corner_share(m.case)) for m in runs if m.ok]
    shares = [(name, s) for name, s in shares if s is not None]
    if not shares:
        return ""
    return ("; the fullest hopper corner holds at the end (25%: the four alike) "
            + ", ".join(f"{name} {100 * s:.0f}%" for name, s in shares))


def finding_1(measured, engine):
    """Every still drain's last stage slowed (the paper's corners). An emptied drain decides
    by its ratio; one cut short only by its lower bound (above SLOWED: slowed), never "not
    slowed", since its tail may yet slow; one arrested above 10% has no last stage."""
    r = _vibration_manipulation(measured, engine)
    still = [r["vs"], r["ns"]]
    if not all(m and m.ok for m in still):
        return "runs missing: " + ", ".join(f"{m.case.name} {_t(m)}" for m in still if m), None
    parts, undecided, trapped, fast = [], [], [], []
    for m in still:
        x, end = m.last_stage_ratio, m.last_stage_end_share
        emptied = math.isfinite(m.time_to_empty_s)
        if m.trapped:
            stage = f"the flow arrested at {m.arrested_s:.3g} s (an arch holds the rest)"
            trapped.append(m.case.name)
        elif not math.isfinite(x):
            stage = "(not reached)"
            undecided.append(m.case.name)
        elif emptied:
            stage = f"last 9% in {x:.2g} x the time at the flow before it"
            if x <= SLOWED:
                fast.append(m.case.name)
        else:
            bound = m.last_stage_bound
            stage = (f"10% -> {100 * end:.2g}% (the run ended first) in {x:.2g} x the time at the "
                     f"flow before it, the whole stage at least {bound:.2g} x at its final rate")
            if not bound > SLOWED:
                undecided.append(m.case.name)
        where = (f" ({100 * m.left_in_hopper_share:.0f}% of it in the hopper)"
                 if math.isfinite(m.left_in_hopper_share) else "")
        parts.append(f"{m.case.name}: {stage}, empty {_t(m)}{where}")
    text = "; ".join(parts)
    if trapped:       # the drain stops short of any last stage: not the paper's slow tail
        return (text + f"; in {' and '.join(trapped)} the powder is held by an arch above 10% of "
                "the fill: no last stage to slow"), False
    if fast:          # the paper's tail is slow in every still drain: one that is not decides
        return text + f"; the last stage of {' and '.join(fast)} is no slower than {SLOWED:g} x", False
    if undecided:
        return text + f"; {' and '.join(undecided)} cannot decide it: not measured", None
    return text, True


def _manipulation_pair(precessed: Measured, still: Measured) -> tuple[bool | None, str]:
    """Whether precession removed what the still drain left, and why not when it did not."""
    if still.trapped:
        # held by an arch: precession removes it if its drain gets past 10% of the fill
        if precessed.left_share <= 0.10:
            return True, ""
        if math.isfinite(precessed.arrested_s):
            return False, f"{precessed.case.name} arrests too, above 10% of the fill"
        return None, f"{precessed.case.name} was still draining above 10% when it ended"
    if still.left_share > 0.10:
        # the trapped powder is the last stage's: a still run that never got there
        return None, f"{still.case.name} ended above 10% of the fill"
    if _better(precessed, still):
        return True, ""
    return False, f"{precessed.case.name} leaves as much as {still.case.name} or more"


def finding_2(measured, engine):
    r = _vibration_manipulation(measured, engine)
    pairs = [(r["vp"], r["vs"]), (r["np"], r["ns"])]
    if not all(a and a.ok and b and b.ok for a, b in pairs):
        return "runs missing", None
    parts, verdicts = [], []
    for precessed, still in pairs:
        arrested = f" (arrested at {still.arrested_s:.3g} s)" if still.trapped else ""
        parts.append(f"{still.case.name} {_t(still)}{arrested} -> precessed {_t(precessed)}")
        verdicts.append(_manipulation_pair(precessed, still))
    text = "; ".join(parts) + _corners(m for pair in pairs for m in pair)
    failed = [why for ok, why in verdicts if ok is False]
    if failed:
        return text + "; " + "; ".join(failed), False
    open_ = [why for ok, why in verdicts if ok is None]
    if open_:
        return text + "; " + "; ".join(open_) + ": not measured", None
    return text, True


def finding_3(measured, engine):
    r = _vibration_manipulation(measured, engine)
    if not all(r[k] and r[k].ok for k in ("vp", "vs", "ns")):
        return "runs missing", None

    def flow(m):   # a complete run that drained under 1% of its fill: no flow
        return m.rate_kg_s if math.isfinite(m.rate_kg_s) else 0.0
    vs, ns = flow(r["vs"]), flow(r["ns"])
    if vs == 0.0 and ns == 0.0:
        return "neither still run flows", None
    by_vib = vs / ns - 1 if ns > 0 else math.inf
    manip = [(p, q) for p, q in ((r["vp"], r["vs"]), (r["np"], r["ns"]))
             if p and p.ok and flow(p) > 0 and flow(q) > 0]
    by_manip = max((abs(flow(p) / flow(q) - 1) for p, q in manip), default=math.nan)
    text = (f"rate vibrated {_rate(r['vs'])}, not vibrated {_rate(r['ns'])} "
            + (f"({100 * by_vib:+.0f}%)" if math.isfinite(by_vib) else "(no flow unvibrated)")
            + (f"; precession changes it by {100 * by_manip:.1f}% at most "
               f"({' and '.join(q.case.name for _, q in manip)} against precessed)"
               if manip else "; no precessed pair flows"))
    if not manip:
        return text, None
    # the paper: vibration raises the maximum flow, manipulation leaves it
    return text, by_manip < CHANGE and by_vib > CHANGE


def finding_4(measured, engine):
    runs = [m for m in measured if m.case.sweep.startswith("frequency") and m.case.engine == engine]
    done = [m for m in runs if m.ok and math.isfinite(m.rate_kg_s)]
    if len(done) < 5:
        return f"{len(done)} of {len(runs)} frequencies measured (Eq 41 needs 5)", None
    f = np.array([frequency_Hz(m) for m in done])
    rates = np.array([m.rate_kg_s for m in done])
    fit = fit_eq41(f, rates)
    if fit is None:
        return "no Eq 41 fit", None
    slope, sd = fit.slope_at(float(f.max()))
    ordered = sorted(zip(f, done), key=lambda p: p[0])
    text = (f"{', '.join(f'{x:g} Hz {_rate(m)}' for x, m in ordered)}; "
            f"{fit}; d ln m / d ln f at {f.max():g} Hz = {slope:.2f} +- {sd:.2g}")
    states = [duct_state(m.case) for _, m in ordered]
    if all(states):    # why the flow moves with f: the powder the walls leave in the duct
        text += ("; in the duct at 0.5 s alpha " + ", ".join(f"{st.alpha:.3g}" for st in states)
                 + " and Theta " + ", ".join(f"{st.theta_m2_s2:.2g}" for st in states) + " m2/s2")
    if abs(slope) + sd < PLATEAU_SLOPE:
        return text, True
    if abs(slope) - sd > PLATEAU_SLOPE:
        return text, False
    return text + f" (within one sd of the plateau's {PLATEAU_SLOPE:g}: undecided)", None


def frequency_Hz(m: Measured) -> float:
    scene, _ = m.case.scene_and_variant
    return scene.operations.vibration[0].frequency_Hz


def _angles(measured, engine, omega):
    out = {}
    for m in measured:
        if not m.case.sweep.startswith("precession") or m.case.engine != engine:
            continue
        scene, _ = m.case.scene_and_variant
        man = scene.operations.manipulation
        angle = man.precession_half_angle_deg if man else 0.0
        if angle == 0 or (man and math.isclose(man.precession_rate_rad_s, omega)):
            out[angle] = m
    return dict(sorted(out.items()))


def finding_5(measured, engine):
    # the paper claims the minimum at both rates: one rate measured at every angle without it
    # decides "no" before the other rate is complete
    parts, verdicts = [], []
    for omega in (0.1, 1.0):
        runs = _angles(measured, engine, omega)
        if len(runs) < 5 or not all(m.ok for m in runs.values()):
            parts.append(f"{omega:g} rad/s: {sum(m.ok for m in runs.values())} of 5 angles measured"
                         + "".join(f", {a:g} deg {_t(runs[a])}" for a in runs if runs[a].ok))
            verdicts.append(None)
            continue
        best = min(runs, key=lambda a: _drain_key(runs[a]))
        edges = (min(runs), max(runs))
        verdicts.append(5 <= best <= 10 and all(_better(runs[best], runs[a]) for a in edges))
        by = "time to empty" if math.isfinite(runs[best].time_to_empty_s) else "share left at the end"
        parts.append(f"{omega:g} rad/s: " + ", ".join(f"{a:g} deg {_t(runs[a])}" for a in runs)
                     + f" (best by {by}: {best:g} deg)")
    both = {m.case.name: m for omega in (0.1, 1.0) for m in _angles(measured, engine, omega).values()}
    text = "; ".join(parts) + _corners(both.values())
    if False in verdicts:
        return text, False
    return text, None if None in verdicts else True


def finding_6(measured, engine):
    slow, fast = _angles(measured, engine, 0.1), _angles(measured, engine, 1.0)
    angles = sorted({a for a in (*slow, *fast) if a})
    pairs = [(a, slow[a], fast[a]) for a in angles
             if a in slow and a in fast and slow[a].ok and fast[a].ok]
    if not pairs:
        return "runs missing", None
    raised = [_better(s, f) for _, s, f in pairs]     # the faster precession drains worse
    text = "; ".join(f"{a:g} deg: {_t(s)} at 0.1 rad/s, {_t(f)} at 1 rad/s" for a, s, f in pairs)
    text += f" (1 rad/s worse in {sum(raised)} of {len(raised)})" + _centrifugal(*pairs[0][1:])
    # a majority of some pairs is no verdict: the pairs left out could turn it
    if len(pairs) < len(angles):
        return text + f"; {len(pairs)} of {len(angles)} angle pairs measured", None
    return text, sum(raised) > len(raised) / 2


def _centrifugal(slow: Measured, fast: Measured) -> str:
    """What sets the paper's mechanism apart from the sweep: Eq 38's acceleration, omega^2 r
    at the domain's farthest point from the axis, against g; and how far gravity's azimuth
    turns over the drain (omega t)."""
    scene, _ = fast.case.scene_and_variant
    g, man = scene.geometry, scene.operations.manipulation
    half_m = max(g.hopper_width_m, g.outlet_width_m) / 2
    top_m = wavy_duct_heights_m(g)[3]
    axis = np.asarray(man.axis, dtype=float) / np.linalg.norm(man.axis)
    corners = np.array([(x, y, z) for x in (-half_m, half_m) for y in (0.0, top_m)
                        for z in (-half_m, half_m)]) - np.asarray(man.origin_m)
    r_m = float(np.max(np.linalg.norm(corners - np.outer(corners @ axis, axis), axis=1)))
    omega = man.precession_rate_rad_s
    share = omega ** 2 * r_m / float(np.linalg.norm(scene.operations.gravity_m_s2))
    return (f"; Eq 38 at {omega:g} rad/s is at most {100 * share:.2g}% of g here (r <= "
            f"{1e3 * r_m:.2g} mm from the axis), while gravity's azimuth turns {omega * fast.simulated_s:.2g}"
            f" rad over the {fast.simulated_s:.2g} s drain ({_turn(slow):.2g} rad at {_turn(slow, rate=True):g} rad/s)")


def _turn(m: Measured, rate: bool = False) -> float:
    omega = m.case.scene_and_variant[0].operations.manipulation.precession_rate_rad_s
    return omega if rate else omega * m.simulated_s


def finding_7(measured, engine):
    runs = [m for m in measured if m.case.sweep.startswith("separation") and m.case.engine == engine]
    done = [m for m in runs if m.ok]
    if len(done) < 3:
        return f"{len(done)} of {len(runs)} separations measured (3 needed)", None
    gaps = {gap_m(m): m for m in done}
    widest = gaps[max(gaps)]
    if not math.isfinite(widest.rate_kg_s) or widest.rate_kg_s <= 0:
        return f"the widest gap ({1e3 * max(gaps):g} mm) does not flow", None
    # a complete run that drained under 1% of its fill has no rate, and one held by an arch
    # stopped: no flow
    flows = {g: (m.rate_kg_s if math.isfinite(m.rate_kg_s) and not m.trapped else 0.0)
             for g, m in sorted(gaps.items())}
    text = ", ".join(f"{1e3 * g:g} mm {_rate(gaps[g])}" for g in flows)
    if len(done) < len(runs):
        text += f" ({len(runs) - len(done)} of {len(runs)} separations not measured)"
    none = [g for g, r in flows.items() if r < NO_FLOW * widest.rate_kg_s]
    if none:
        if any(flows[g] >= NO_FLOW * widest.rate_kg_s for g in flows if g < max(none)):
            return text + "; a narrower gap flows where a wider one does not: not monotone", None
        return text + f"; no flow at {1e3 * max(none):g} mm and below", True
    # every gap flows: the paper too inferred its no-flow gap from the trend (Beverloo's law
    # of a square opening, W ~ (g - g0)^2.5, fitted to the rates; g0 > 0: flow stops there)
    _, g0, sd = no_flow_gap(list(flows), list(flows.values()))
    text += f"; fit W ~ (g - g0)^2.5: g0 = {1e3 * g0:.2g} +- {1e3 * sd:.2g} mm"
    if len(flows) < MIN_FIT_GAPS:   # one degree of freedom: its sd is no test
        return text + f" ({MIN_FIT_GAPS} gaps needed for a verdict from the fit)", None
    if g0 - sd > 0:
        return text + " (nothing flows below g0)", True
    if g0 + sd < 0:
        return text + " (no gap where flow stops)", False
    return text + " (g0 within one sd of 0: undecided)", None


def no_flow_law(g, a, g0):
    """Beverloo's law for the duct's square gap x gap opening: W = a (g - g0)^2.5, zero
    below g0 (the slot law's 1.5 is for an opening long in one direction)."""
    return a * np.clip(np.asarray(g, float) - g0, 0.0, None) ** 2.5


def no_flow_gap(gaps_m: list[float], rates_kg_s: list[float]) -> tuple[float, float, float]:
    """(a, g0, the standard deviation of g0) of no_flow_law fitted to rates at gaps (scipy
    curve_fit); inf sd with fewer than three gaps."""
    from scipy.optimize import curve_fit
    g, w = np.asarray(gaps_m, float), np.asarray(rates_kg_s, float)
    # start from the straight line of W^(1/2.5) against g, whose root is g0
    slope, intercept = np.polyfit(g, w ** 0.4, 1)
    g0_start = -intercept / slope if slope > 0 else 0.0
    if len(g) < 3:
        return max(slope, 0.0) ** 2.5, float(g0_start), math.inf
    popt, pcov = curve_fit(no_flow_law, g, w, p0=(max(slope, 1e-12) ** 2.5, min(g0_start, 0.9 * g.min())),
                           bounds=([0.0, -np.inf], [np.inf, float(g.min())]), maxfev=20000)
    sd = float(math.sqrt(pcov[1, 1])) if np.isfinite(pcov[1, 1]) and len(g) > 2 else math.inf
    return float(popt[0]), float(popt[1]), sd


def gap_m(m: Measured) -> float:
    scene, _ = m.case.scene_and_variant
    return scene.geometry.duct_gap_m


FINDINGS = {1: finding_1, 2: finding_2, 3: finding_3, 4: finding_4, 5: finding_5, 6: finding_6,
            7: finding_7}


#: the sweep (by the start of its name in studies/duct.toml) whose cases test each finding
SWEEP_OF = {1: "vibration", 2: "vibration", 3: "vibration", 4: "frequency", 5: "precession",
            6: "precession", 7: "separation"}


def _tested(measured: list[Measured], n: int, engine: str):
    if not any(m.case.sweep.startswith(SWEEP_OF[n]) and m.case.engine == engine for m in measured):
        return f"not run: studies/duct.toml has no {engine} cases in this sweep", None
    return FINDINGS[n](measured, engine)


def findings(measured: list[Measured], engines=("continuum", "dem")) -> list[Finding]:
    return [Finding(n, PAPER[n], {e: _tested(measured, n, e) for e in engines}) for n in PAPER]
