"""Field helpers that attach a unit and an allowed range to every scene quantity.

The unit and range live in the field's metadata so that one error formatter
(powderbench.scenes.errors) can name field, value, allowed range and unit for any
problem pydantic finds, without each model spelling its own messages.
"""
from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, Field, Strict, StrictBool
from pydantic_core import PydanticCustomError


def _whole_number(value: Any) -> Any:
    """A count's value as TOML gives it: an integer, or a float without a fractional part
    (2e4); a boolean or a string is refused (pydantic's lax int reads true as 1 and "3"
    as 3), the rest is left to pydantic's int."""
    if isinstance(value, (bool, str)):
        raise PydanticCustomError("int_type", "Input should be a valid integer")
    return value


#: a real number: a TOML integer or float. Strict, so that a boolean, a string or an array
#: is refused naming its key (pydantic's lax float reads true as 1.0 and "1" as 1.0); an
#: integer is still taken, as the float it stands for (the validated value is unchanged).
Real = Annotated[float, Strict()]
#: a whole number (counts: wavelengths, particle budgets, correctors)
Count = Annotated[int, BeforeValidator(_whole_number)]
#: a true/false switch: a number or a string is refused, as a boolean is for a number
Switch = StrictBool


def quantity(unit: str, description: str, *, default: Any = ..., **bounds: float) -> Any:
    """A scene field carrying a physical quantity.

    `bounds` are pydantic's gt / ge / lt / le; they are enforced by pydantic and shown
    back to the user in error messages together with `unit`.
    """
    return Field(default, description=description, json_schema_extra={"unit": unit}, **bounds)


def positive(unit: str, description: str, *, default: Any = ...) -> Any:
    """A strictly positive quantity (sizes, densities, times)."""
    return quantity(unit, description, default=default, gt=0)


def fraction(description: str, *, default: Any = ..., inclusive_upper: bool = False) -> Any:
    """A number in (0, 1) or (0, 1]: packing limits, restitution coefficients."""
    upper = {"le": 1} if inclusive_upper else {"lt": 1}
    return quantity("1", description, default=default, gt=0, **upper)
