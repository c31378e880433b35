"""Numbers must be numbers: for every numeric key of every shipped
scene, powder file and part program, a boolean, a string and an array in its place are
each refused naming that key, with the value given, the allowed range and the unit,
before anything is computed (pydantic's lax mode read `true` as 1 and "1" as 1: the
duct scene's `hopper_width_m = true` became a 1 m hopper, refused on the fill mass).

An integer for a real-valued key is still a number, and validates to the value it
stands for: the shipped scenes keep their hashes (run currency)."""
import copy
import hashlib
import tomllib
from pathlib import Path

import pytest

from powderbench.calibration.powder import POWDER_DIR, parse_powder
from powderbench.part.program import parse_program
from powderbench.paths import REPO
from powderbench.scenes import SceneError, load_scene, parse_scene, scene_hash
from powderbench.scenes.loading import SCENE_DIR


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def numeric_keys(data, path=()):
    """(path, value) of every number and every array of numbers in TOML data, through
    tables and arrays of tables."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield from numeric_keys(v, path + (k,))
    elif isinstance(data, list) and data and all(isinstance(v, dict) for v in data):
        for i, v in enumerate(data):
            yield from numeric_keys(v, path + (i,))
    elif _is_number(data) or (isinstance(data, list) and data and all(map(_is_number, data))):
        yield path, data


def replaced(data, path, value):
    out = copy.deepcopy(data)
    node = out
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return out


def wrong_values(value):
    """A boolean, a string and an array for a number; for an array of numbers, a boolean
    and a string for the array and each of the three for its first element."""
    if not isinstance(value, list):
        return [True, str(value), [value]]
    return [True, str(value), [True, *value[1:]], [str(value[0]), *value[1:]],
            [[value[0]], *value[1:]]]


# each shipped file: (name, raw data, the validating function)
FILES = (
    [(f"scenes/{p.name}", tomllib.loads(p.read_text()), parse_scene)
     for p in sorted(SCENE_DIR.glob("*.toml"))]
    + [(f"powders/{p.name}", tomllib.loads(p.read_text()), parse_powder)
       for p in sorted(POWDER_DIR.glob("*.toml"))]
    + [(str(p.relative_to(REPO)), tomllib.loads(p.read_text()), parse_program)
       for p in sorted((REPO / "parts" / "programs").glob("*.toml"))]
)

CASES = [pytest.param(source, data, check, path, id=f"{source}:{'.'.join(map(str, path))}")
         for source, data, check in FILES for path, _ in numeric_keys(data)]


def test_every_kind_of_file_is_walked():
    kinds = {source.split("/")[0] for source, *_ in (c.values for c in CASES)}
    assert kinds == {"scenes", "powders", "parts"}
    assert len(CASES) > 200


@pytest.mark.parametrize("source,data,check,path", CASES)
def test_a_non_number_is_refused_naming_its_key(source, data, check, path):
    check(data, source)                       # the shipped file itself is valid
    key = ".".join(map(str, path))
    value = data
    for k in path:
        value = value[k]
    for wrong in wrong_values(value):
        with pytest.raises(SceneError) as info:
            check(replaced(data, path, wrong), source)
        named = [p for p in info.value.problems
                 if p.field == key or p.field.startswith(key + ".")]
        assert named, f"{key} = {wrong!r}: no problem names the key: {info.value}"
        p = named[0]
        text = str(p)
        assert any(f"not {kind}" in text for kind in ("a number", "a whole number", "an array")), text
        if p.field == key:
            assert p.value == wrong and type(p.value) is type(wrong)   # the value given
        else:                                 # an element of an array: the element given
            assert p.value == wrong[int(p.field.rsplit(".", 1)[1])]


def test_the_duct_hopper_width_as_a_boolean():
    data = tomllib.loads((SCENE_DIR / "wavy_duct.toml").read_text())
    data["geometry"]["hopper_width_m"] = True
    with pytest.raises(SceneError) as info:
        parse_scene(data, "wavy_duct")
    (p,) = info.value.problems
    assert str(p) == "geometry.hopper_width_m = true: a boolean, not a number; allowed > 0 m; unit m"


def test_a_count_takes_a_whole_float_and_refuses_a_fraction():
    data = tomllib.loads((SCENE_DIR / "wavy_duct.toml").read_text())
    data["levels"]["smoke"]["dem"]["max_particles"] = 2e4
    assert parse_scene(data).levels["smoke"].dem.max_particles == 20000
    data["levels"]["smoke"]["dem"]["max_particles"] = 2.5e4 + 0.5
    with pytest.raises(SceneError, match="levels.smoke.dem.max_particles = 25000.5"):
        parse_scene(data)


def test_a_switch_refuses_a_number():
    data = tomllib.loads((SCENE_DIR / "wavy_duct.toml").read_text())
    data["geometry"]["half_domain"] = 1
    with pytest.raises(SceneError, match="geometry.half_domain = 1: a number, not a boolean"):
        parse_scene(data)


def test_a_set_override_of_a_string_is_refused():
    from powderbench.scenes.overrides import apply_overrides
    with pytest.raises(SceneError, match="fill.mass_kg = '0.1': a string"):
        apply_overrides(load_scene("hall_in625"), ['fill.mass_kg="0.1"'])


#: the scene hashes of the shipped scenes before numbers were made strict, each with the
#: hash of the scene file it was computed from: strictness must not change what a valid
#: scene validates to (an integer for a real key is the float it stands for), or every
#: archived run of the scene would go stale. A scene whose file has changed since is
#: skipped; a deliberate change of what scenes validate to updates this table.
HASHES_BEFORE_STRICT = {
    "conical_hopper": ("1f9cad554aa4c85b", "d8771976fc920730"),
    "hall_alsi10mg": ("d146de71d1aecc34", "c3951adbe31c755a"),
    "hall_in625": ("6be8db391128b22b", "7d18514aa441819d"),
    "slot_hopper": ("e57e21974740838a", "c862ab0da636516f"),
    "vibrated_bed": ("1e343e8f749e3976", "2c2aa036910a5dcf"),
    "wavy_duct": ("d9a294ea11677d30", "5664908c27f4b8cc"),
}


@pytest.mark.parametrize("name", sorted(HASHES_BEFORE_STRICT))
def test_strict_numbers_keep_the_scene_hashes(name):
    file_hash, before = HASHES_BEFORE_STRICT[name]
    path = SCENE_DIR / f"{name}.toml"
    if hashlib.sha256(path.read_bytes()).hexdigest()[:16] != file_hash:
        pytest.skip(f"{path.name} changed since the hashes were recorded")
    assert scene_hash(load_scene(name)) == before


@pytest.mark.parametrize("source,data,check", [pytest.param(*f, id=f[0]) for f in FILES])
def test_every_number_validates_to_the_number_written(source, data, check):
    dumped = check(data, source).model_dump(mode="json")
    for path, value in numeric_keys(data):
        node = dumped
        for k in path:
            node = node[k]
        if isinstance(value, list):
            assert list(node) == value and all(map(_is_number, node)), (path, node)
        else:
            assert node == value and _is_number(node), (path, node)
