"""Scene problems as messages a user can act on: field, value, allowed range, unit.

pydantic's own errors carry a location and a type; this module finds the field's
declared unit and bounds (quantities.py) and writes one line per problem.
"""
from __future__ import annotations

import difflib
import typing
from dataclasses import dataclass
from typing import Any

import annotated_types
from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo


@dataclass(frozen=True)
class Problem:
    field: str
    value: Any
    message: str

    def __str__(self) -> str:
        if self.value is _MISSING:
            shown = "(missing)"
        elif isinstance(self.value, bool):
            shown = "true" if self.value else "false"      # as the scene file spells it
        else:
            shown = repr(self.value)
        return f"{self.field} = {shown}: {self.message}"


_MISSING = object()


class SceneError(ValueError):
    """A scene that cannot be run; carries every problem found."""

    def __init__(self, source: str, problems: list[Problem]):
        self.source = source
        self.problems = problems
        lines = "\n".join(f"  - {p}" for p in problems)
        super().__init__(f"{source}: {len(problems)} problem(s)\n{lines}")


def unit_of(info: FieldInfo | None) -> str | None:
    extra = info.json_schema_extra if info is not None else None
    return extra.get("unit") if isinstance(extra, dict) else None


def allowed_range(info: FieldInfo | None) -> str | None:
    """'> 0 m', 'in (0, 1]', ... from the field's declared bounds."""
    if info is None:
        return None
    lower = upper = None
    for m in info.metadata:
        if isinstance(m, annotated_types.Gt):
            lower = ("(", m.gt)
        elif isinstance(m, annotated_types.Ge):
            lower = ("[", m.ge)
        elif isinstance(m, annotated_types.Lt):
            upper = (")", m.lt)
        elif isinstance(m, annotated_types.Le):
            upper = ("]", m.le)
    unit = unit_of(info)
    suffix = f" {unit}" if unit and unit != "1" else ""
    if lower and upper:
        return f"in {lower[0]}{lower[1]}, {upper[1]}{upper[0]}{suffix}"
    if lower:
        return f"{'>' if lower[0] == '(' else '>='} {lower[1]}{suffix}"
    if upper:
        return f"{'<' if upper[0] == ')' else '<='} {upper[1]}{suffix}"
    return None


def describe(info: FieldInfo | None) -> str:
    """'allowed: in (0, 1]; unit: 1' for a message's tail."""
    parts = []
    rng = allowed_range(info)
    if rng:
        parts.append(f"allowed {rng}")
    unit = unit_of(info)
    if unit:
        parts.append(f"unit {unit}")
    return "; ".join(parts)


def _model_classes(annotation: Any) -> list[type[BaseModel]]:
    """BaseModel classes an annotation can hold (through Optional, Union, tuple, dict)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    found = []
    for arg in typing.get_args(annotation):
        found.extend(_model_classes(arg))
    return found


def _union_member(members: list[type[BaseModel]], tag: Any) -> type[BaseModel] | None:
    for m in members:
        kind = m.model_fields.get("kind")
        if kind is not None and tag in typing.get_args(kind.annotation):
            return m
    return None


def _is_container(annotation: Any) -> bool:
    """True for tuple/list/dict fields (possibly optional): their next loc is an index/key."""
    origin = typing.get_origin(annotation)
    if origin in (tuple, list, dict):
        return True
    return any(_is_container(a) for a in typing.get_args(annotation)
               if typing.get_origin(a) in (tuple, list, dict))


def resolve(root: type[BaseModel], loc: tuple) -> tuple[str, type[BaseModel] | None, FieldInfo | None]:
    """For a pydantic error location: the dotted field name the user wrote, the model
    that owns its last key, and that key's FieldInfo (None for unknown keys)."""
    parts: list[str] = []
    owner: type[BaseModel] | None = root
    parent: type[BaseModel] | None = None
    info: FieldInfo | None = None
    union: list[type[BaseModel]] | None = None
    expect_index = False
    for part in loc:
        if union is not None:  # the tag of a discriminated union, not a key the user wrote
            owner, union = _union_member(union, part), None
            continue
        parts.append(str(part))
        if expect_index:  # a tuple index or a dict key: the element model stays the owner
            expect_index = False
            continue
        if owner is not None and isinstance(part, str) and part in owner.model_fields:
            parent, info = owner, owner.model_fields[part]
            members = _model_classes(info.annotation)
            owner = members[0] if len(members) == 1 else None
            union = members if len(members) > 1 else None
            expect_index = _is_container(info.annotation)
            continue
        parent, info, owner = owner, None, None  # a key the model does not know
    return ".".join(parts), parent, info


def _in_table(model: type[BaseModel], key: str) -> list[str]:
    """['continuum.cell_size_m'] for a key written at the level of `model` that is a field
    of one of its tables, by its own name or prefixed with the table's name and '_' (the
    flat layout of levels and ladders before their engine tables: cell_size_m at the top of
    a level, the DEM keys as dem_<key>)."""
    found = []
    for table, info in model.model_fields.items():
        members = _model_classes(info.annotation)
        if len(members) != 1 or _is_container(info.annotation):
            continue
        for sub in members[0].model_fields:
            if key in (sub, f"{table}_{sub}"):
                found.append(f"{table}.{sub}")
    return found



#: keys the schema once had and no engine used: a scene that sets one is told why it went
WITHDRAWN_KEYS = {
    "size_distribution": "no engine uses a size distribution (the DEM inserts one diameter, the "
                         "continuum takes one): give the Sauter mean as powder.mean_diameter_m",
}


#: pydantic's error types for a value of the wrong kind, and what the key wants instead
_TYPE_ERRORS = {"float_type": "a number", "int_type": "a whole number",
                "bool_type": "a boolean (true or false)",
                "tuple_type": "an array", "list_type": "an array"}


def _what(value: Any) -> str:
    """'a boolean', 'a string', ...: the TOML kind of a value given for a key."""
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string (a number is written without quotes)" if _numeric_text(value) \
            else "a string"
    if isinstance(value, (list, tuple)):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, float) and not value.is_integer():
        return "a number with a fractional part"
    return "a number" if isinstance(value, (int, float)) else type(value).__name__


def _numeric_text(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def problems_from_validation(err: ValidationError, root: type[BaseModel]) -> list[Problem]:
    problems = []
    for e in err.errors():
        loc = tuple(e["loc"])
        field, parent, info = resolve(root, loc)
        value = e.get("input", _MISSING)
        kind = e["type"]
        if kind == "missing":
            tables = _model_classes(info.annotation) if info is not None else []
            if len(tables) == 1:
                # a required table: say what it must hold
                needs = [k for k, f in tables[0].model_fields.items() if f.is_required()]
                problems.append(Problem(field, _MISSING, f"required table [{field}] is missing"
                                        + (f"; it needs {', '.join(needs)}" if needs else "")))
                continue
            tail = describe(info)
            problems.append(Problem(field, _MISSING,
                                    "required field is missing" + (f" ({tail})" if tail else "")))
        elif kind == "extra_forbidden":
            valid = sorted(parent.model_fields) if parent else []
            near = difflib.get_close_matches(str(loc[-1]), valid, n=1, cutoff=0.5)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            moved = _in_table(parent, str(loc[-1])) if parent else []
            if moved:
                at = field.rsplit(".", 1)[0] + "." if "." in field else ""
                hint = "; it belongs in a table: write it as " + " or ".join(at + m for m in moved)
            # a quantity's key without its unit suffix (duration for duration_s)
            unitless = [k for k in valid if k.startswith(f"{loc[-1]}_") and parent is not None
                        and unit_of(parent.model_fields[k])]
            if unitless:
                k = unitless[0]
                hint = f"; the key has no unit: write '{k}' (unit {unit_of(parent.model_fields[k])})"
            if str(loc[-1]) in WITHDRAWN_KEYS:
                hint = "; " + WITHDRAWN_KEYS[str(loc[-1])]
            problems.append(Problem(field, value, f"unknown key{hint} (valid keys: {', '.join(valid)})"))
        elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
            problems.append(Problem(field, value, f"out of range; {describe(info)}"))
        elif kind in _TYPE_ERRORS:
            want = _TYPE_ERRORS[kind]
            tail = describe(info) if allowed_range(info) else \
                "; ".join(([] if want == "an array" else [f"allowed {want}"]) +
                          ([f"unit {unit_of(info)}"] if unit_of(info) else []))
            problems.append(Problem(field, value, f"{_what(value)}, not {want}"
                                    + (f"; {tail}" if tail else "")))
        elif kind == "union_tag_invalid":
            expected = e.get("ctx", {}).get("expected_tags", "")
            problems.append(Problem(field + ".kind", e.get("ctx", {}).get("tag", value),
                                    f"unknown kind; allowed: {expected}"))
        elif kind == "literal_error":
            problems.append(Problem(field, value, f"not allowed; allowed: {e['ctx']['expected']}"))
        else:
            tail = describe(info)
            problems.append(Problem(field, value, e["msg"] + (f" ({tail})" if tail else "")))
    return problems
