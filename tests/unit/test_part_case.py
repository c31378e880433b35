"""A part's program turned into the solver's inputs (powderbench/part/case.py), the search's
stated design and its ranking (search.py), and the powder by name (powders.py). Pure
Python: the same inputs are run by the real solver in tests/openfoam/test_part_run.py."""
import math

import pandas as pd
import pytest

from powderbench.part.case import gravity_program, part_spec, vibration_schedule
from powderbench.part.powders import powder_scene
from powderbench.part.program import parse_program
from powderbench.part.run import PartRun, program_slug
from powderbench.part.search import PRECESSION, SEARCH_S, VIBRATION, rank
from powderbench.part.surface import PartRefusal

PROGRAM = parse_program({"name": "hold, invert and shake", "step": [
    {"duration_s": 0.5, "gravity_direction": [0, -2, 0]},
    {"duration_s": 1.0, "gravity_direction": [0, 1, 0],
     "vibration": {"walls": ["walls"], "frequency_Hz": 20, "amplitude_m": 1.25e-3},
     "precession": {"half_angle_deg": 10, "rate_rad_s": 1}},
    {"duration_s": 0.25, "gravity_direction": [1, 0, 0],
     "vibration": {"walls": ["walls", "lid"], "frequency_Hz": 40, "amplitude_m": 1e-4}},
]})


def test_vibration_windows_are_the_steps_that_vibrate_each_wall():
    # step k starts at the sum of the earlier durations: 0, 0.5, 1.5
    assert vibration_schedule(PROGRAM, "walls") == [[0.5, 1.5, 20, 1.25e-3], [1.5, 1.75, 40, 1e-4]]
    assert vibration_schedule(PROGRAM, "lid") == [[1.5, 1.75, 40, 1e-4]]
    assert vibration_schedule(PROGRAM, "floor") == []


def test_gravity_program_has_one_entry_per_step_with_unit_directions():
    gm = gravity_program(_spec(), (1e-3, 2e-3, 3e-3))
    assert gm["type"] == "program" and gm["origin"] == [1e-3, 2e-3, 3e-3]
    durations = [s["duration"] for s in gm["steps"]]
    assert durations == [0.5, 1.0, 0.25]
    assert gm["steps"][0]["direction"] == [0.0, -1.0, 0.0]    # normalised by the schema
    assert gm["steps"][1]["halfAngle"] == 10 and gm["steps"][1]["omega"] == 1
    assert "halfAngle" not in gm["steps"][2]                  # a still step: gravity only


def _spec():
    return part_spec("box", powder_scene("in625"), PROGRAM, ["walls", "lid", "outlet"],
                     "outlet", 0.5e-3, 50e-9)


def test_the_part_spec_names_its_walls_mass_and_models():
    spec = _spec()
    assert spec.open_patches == ["outlet"] and spec.wall_patches == ["walls", "lid"]
    # IN625 of the Hall scene, settled at 0.55: rho alpha V
    assert spec.initial_mass_kg == pytest.approx(8501.2 * 0.55 * 50e-9, rel=1e-12)
    # the 40 Hz step caps the time step at 1/(48 f) (the scenes' vibration rule)
    assert spec.max_delta_t_s() == pytest.approx(min(2e-4, 1 / (48 * 40)), rel=1e-12)
    choices = {c.name: c for c in spec.selection.choices}
    assert choices["vibrating_wall:lid"].active and "steps [2]" in choices["vibrating_wall:lid"].reason
    assert choices["vibrating_wall:walls"].reason.endswith("steps [1, 2]")
    assert "steps [1] precess" in choices["program_gravity"].reason
    # IN625 at 34 um is Geldart B in the Hall scene's own selection: no cohesion
    assert not choices["cohesion"].active
    # vibrated in some step, a fine powder gets the scenes' Srivastava-Sundaresan friction
    assert choices["friction"].key == "SrivastavaSundaresan"
    assert "vibrated fine powder" in choices["friction"].reason
    still = parse_program({"name": "still", "step": [{"duration_s": 1, "gravity_direction": [0, 1, 0]}]})
    calm = part_spec("box", powder_scene("in625"), still, ["walls", "outlet"], "outlet", 5e-4, 5e-8)
    assert next(c for c in calm.selection.choices if c.name == "friction").key == "JohnsonJacksonSchaeffer"
    assert not any(c.engine == "dem" for c in spec.selection.choices)


def test_unknown_powder_is_refused_with_the_allowed_names():
    with pytest.raises(PartRefusal, match=r"--powder = 'glass': allowed in625, alsi10mg"):
        powder_scene("glass")


def test_program_slug_is_stable_and_tells_programs_apart():
    other = parse_program({**PROGRAM.model_dump(), "step": [s.model_dump(exclude_none=True)
                                                             for s in PROGRAM.step[:2]]})
    assert program_slug(PROGRAM) == program_slug(PROGRAM)
    assert program_slug(PROGRAM).startswith("hold_invert_and_shake-")
    assert program_slug(other) != program_slug(PROGRAM)


class _Run(PartRun):
    def __init__(self, left, empty_s):
        t = [0.0, 1.0] if empty_s is None else [0.0, empty_s]
        super().__init__(None, None, pd.DataFrame({"t_s": t, "mass_left_fraction_1": [1.0, left]}))


def test_rank_puts_emptied_programs_first_then_least_left():
    a, b, c, d = _Run(0.3, None), _Run(0.05, None), _Run(0.01, 0.8), _Run(0.005, 0.4)
    assert rank([a, b, c, d]) == [d, c, b, a]


def test_search_design_is_the_stated_one():
    assert set(SEARCH_S) == {"smoke", "standard", "fine"}
    # the duct scene's vibration and the duct study's precession (search.py docstring)
    assert VIBRATION == {"frequency_Hz": 20.0, "amplitude_m": 1.25e-3}
    assert PRECESSION == {"half_angle_deg": 10.0, "rate_rad_s": 1.0}
    v_rms = VIBRATION["amplitude_m"] * 2 * math.pi * VIBRATION["frequency_Hz"] / math.sqrt(2)
    assert v_rms == pytest.approx(0.111, abs=1e-3)


@pytest.mark.parametrize("seconds", [0.0, -1.0, 121.0])
def test_search_seconds_out_of_range_is_refused_before_the_mesh(tmp_path, seconds):
    from powderbench.paths import REPO
    from powderbench.part.search import prepare
    with pytest.raises(PartRefusal, match=r"--search-seconds = .*: allowed \(0, 120\] s"):
        prepare(REPO / "parts" / "u_bend.stl", "mm", "outlet", "smoke", seconds, root=tmp_path)
    assert not any(tmp_path.iterdir())      # nothing meshed


@pytest.mark.parametrize("down, count", [([0.0, 1.0, 0.0], 8), ([0.0, -1.0, 0.0], 4)])
def test_search_design_has_each_orientation_once(monkeypatch, down, count):
    # a part drained at its bottom as drawn (the lattice) is upright when its outlet is down:
    # one orientation, 2 x 2 programs, none run twice under two names
    from powderbench.part import search
    monkeypatch.setattr(search, "outlet_down", lambda *a: (down, "outlet down"))
    programs = search.design({"directory": ".", "outlet": "outlet", "bounds_m": None}, "smoke", ["walls"])
    assert len(programs) == count
    assert len({p.step[0].model_dump_json() for p in programs}) == count
