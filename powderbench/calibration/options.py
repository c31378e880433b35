"""The calibration commands' options checked before any run (`powderbench calibrate`,
`powderbench calibrate-c0`): a value they cannot use is refused, naming the option, the
value and what is allowed."""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..scenes import Scene
from .powder import PowderFile


class OptionRefused(ValueError):
    """An option refused before any run; the message names it, its value and what is allowed."""


def _listed(values) -> str:
    return ", ".join(x if isinstance(x, str) else f"{x:g}" for x in values)


def check_chute_options(powder: PowderFile, angles: list[float] | None,
                        closures: list[str] | None, cells: list[float] | None) -> None:
    """--check-angle, --check-closure and --check-cells: each must be in the powder file's
    chute lists, since a check the file does not list would run nothing."""
    chute = powder.chute
    unknown = [a for a in angles or () if not any(math.isclose(a, s) for s in chute.angles_deg)]
    if unknown:
        raise OptionRefused(f"--check-angle = {unknown[0]:g} deg: allowed the powder's chute angles "
                            f"{_listed(sorted(chute.angles_deg))} deg")
    for option, given, listed, same, unit in (
            ("--check-closure", closures, chute.continuum_closure, str.__eq__, ""),
            ("--check-cells", cells, chute.continuum_cell_diameters, math.isclose,
             " particle diameters")):
        for g in given or ():
            if not any(same(g, x) for x in listed):
                raise OptionRefused((f"{option} = {g:g}{unit}" if unit else f"{option} = {g}")
                                    + f"\n  allowed the powder file's chute list: {_listed(listed)}"
                                      f"{unit} (powders/{powder.name}.toml)")


@dataclass(frozen=True)
class C0Target:
    """What calibrate-c0 calibrates: the scene at a level (a continuum rung's own scene with
    --rung), against a time to empty (measured, or a reference rung's rate)."""
    scene: Scene
    level: str
    time_to_empty_s: float
    reference: str = ""        # the line naming the reference rung's rate, with --match-rung


def c0_target(scene: Scene, level: str, time_to_empty_s: float | None,
              rung: int | None = None, match_rung: int | None = None) -> C0Target:
    """--rung and --match-rung checked against the scene's continuum ladder, and the target
    time: given, or the scene's fill at the Eq 39 rate of rung `match_rung` at its own C0."""
    from ..tradeoff import c0_transfer
    from ..tradeoff.rungs import rungs
    ladder = rungs(scene, "continuum")
    for name, value in (("rung", rung), ("match_rung", match_rung)):
        if value is not None and not 0 <= value < len(ladder):
            raise OptionRefused(f"--{name.replace('_', '-')} {value}: {scene.name} has "
                                + (f"continuum rungs 0-{len(ladder) - 1} (ladder.continuum.cell_size_m)"
                                   if ladder else "no continuum [ladder]"))
    reference = ""
    if match_rung is not None:
        rate, why = c0_transfer.reference_rate_kg_s(scene, match_rung)
        if why:
            raise OptionRefused(f"--match-rung {match_rung}: no current Eq 39 rate ({why}); run it "
                                f"first: python -m powderbench.tradeoff.sweep rung {scene.name} "
                                f"continuum {match_rung}")
        time_to_empty_s = scene.fill.mass_kg / rate
        ref = ladder[match_rung]
        reference = (f"reference: {ref.level_name} (h = {ref.level.continuum.cell_size_m:g} m) at "
                     f"C0 = {scene.powder.cohesion.c0:g}: {1e3 * rate:.4g} g/s")
    if time_to_empty_s is None:
        raise OptionRefused("give --time-to-empty (s) or --match-rung")
    if rung is not None:
        scene, level = ladder[rung].scene, ladder[rung].level_name
    return C0Target(scene, level, time_to_empty_s, reference)
