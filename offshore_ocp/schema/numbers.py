"""The number types of problem files: a real, finite number of the right kind, never a bool.

pydantic's lax ``float`` takes ``true`` as 1.0, the text "1.5" as 1.5 and ``.nan`` / ``.inf``
through every range check (a comparison with NaN is false both ways); its strict one refuses
the integers YAML users write (``mass: 500``). These types sit in between:

- :data:`Finite` (a "number" in the key reference): an int or a float, converted to float;
  NaN and +-inf are refused (null is how a file says "none"); so are bools, text, lists.
  One text is a number: the exponent form PyYAML (a YAML 1.1 reader) leaves as text,
  ``5.0265e8``, which YAML 1.2 and every reader of the file take as a number.
- :data:`Count` (an "integer"): an int, never a bool and never a float, not even 4.0 (a count
  with a decimal point is a sign the key was mistaken for another).

A range goes on the field as usual (``Field(1.0, gt=0, le=10)``), or on the type for the items
of a tuple or list (:func:`bounded`).
"""
import math
import numbers
import re
from typing import Annotated

from pydantic import BeforeValidator, Field
from pydantic_core import PydanticCustomError

# YAML 1.2's floats with an exponent that YAML 1.1 reads as text: no dot, or no sign in the exponent
EXPONENT_FORM = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+")


def describe(value):
    """How the user wrote ``value`` in the file, for a message."""
    if isinstance(value, bool):
        return "true/false"
    if value is None:
        return "null"
    if isinstance(value, str):
        shown = value if len(value) <= 30 else value[:27] + "..."
        return f"the text {shown!r}"
    if isinstance(value, float) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
    if isinstance(value, numbers.Real):
        return repr(float(value)) if isinstance(value, float) else str(value)
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, dict):
        return "a block of keys"
    return f"a {type(value).__name__}"


def _finite(value):
    if isinstance(value, str) and EXPONENT_FORM.fullmatch(value.strip()):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise PydanticCustomError("number_type", "Input should be a valid number, not {what}",
                                  {"what": describe(value)})
    try:
        number = float(value)
    except OverflowError:
        number, value = math.inf, "a number too large for a float"
    if not math.isfinite(number):
        raise PydanticCustomError("finite_number", "Input should be a finite number, not {what}",
                                  {"what": value if isinstance(value, str) else describe(number)})
    return number


def _count(value):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise PydanticCustomError("int_type", "Input should be a valid integer, not {what}",
                                  {"what": describe(value)})
    return int(value)


Finite = Annotated[float, BeforeValidator(_finite)]
Count = Annotated[int, BeforeValidator(_count)]


def bounded(kind=Finite, **limits):
    """``kind`` within ``limits`` (gt, ge, lt, le): the type of a tuple's or list's items."""
    return Annotated[kind, Field(**limits)]
