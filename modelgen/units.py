"""A value with its unit, one way for every printout: "3000 rpm", "600 N m", "204.6 µm", "Omega = 0.9".

A unit "1" (a dimensionless model's) is not printed; metres are scaled to µm or mm where that reads
better (one scale for a group of values: `length_scale`); a setting whose name is its unit (the face
gear's speed "rpm", in rpm) is printed once ("3000 rpm", never "rpm 3000 rpm" nor "rpm = 3000 rpm").
"""

from __future__ import annotations

from collections.abc import Iterable

# spellings a model file or older printouts may use, and what is printed
_SPELLING = {"um": "µm", "urad": "µrad", "1": "", "": ""}
_LENGTHS = (("m", 1.0), ("mm", 1e3), ("µm", 1e6))


def unit_text(unit: str) -> str:
    """The unit as printed: 'um' -> 'µm', '1' (dimensionless) -> ''."""
    return _SPELLING.get(unit, unit)


def length_scale(unit: str, values: Iterable[float] = ()) -> tuple[float, str]:
    """(factor, unit) to print `values` of `unit` with: metres as m, mm or µm by the largest finite
    magnitude among them (µm below 1 mm, mm below 1 m); any other unit unscaled.

    >>> length_scale("m", [2.05e-4, -1.2e-4])
    (1000000.0, 'µm')
    >>> length_scale("rpm", [3000])
    (1.0, 'rpm')
    """
    if unit != "m":
        return 1.0, unit_text(unit)
    finite = [abs(float(v)) for v in values if abs(float(v)) < float("inf")]
    largest = max(finite, default=0.0)
    if largest == 0.0 or largest >= 1.0:
        return 1.0, "m"
    return (1e3, "mm") if largest >= 1e-3 else (1e6, "µm")


def quantity(value: float, unit: str, spec: str = "g", *, scale: tuple[float, str] | None = None) -> str:
    """'3000 rpm', '204.6 µm' (metres scaled, or by `scale` from `length_scale`), '0.9' for unit '1'.

    >>> quantity(3000, "rpm"), quantity(2.0461e-4, "m", ".4g"), quantity(0.9, "1")
    ('3000 rpm', '204.6 µm', '0.9')
    """
    factor, shown = scale if scale is not None else length_scale(unit, [value])
    text = format(float(value) * factor, spec)
    return f"{text} {shown}" if shown else text


def quantities(values: Iterable[float], unit: str, spec: str = "g", sep: str = ", ") -> str:
    """Several values of one unit, one scale, the unit once at the end: '204.6, -120 µm'."""
    values = [float(v) for v in values]
    factor, shown = length_scale(unit, values)
    text = sep.join(format(v * factor, spec) for v in values)
    return f"{text} {shown}" if shown and values else text


def setting(name: str, value: float, unit: str, spec: str = "g") -> str:
    """A named setting: 'T_1 = 600 N m', 'Omega = 0.9'; '3000 rpm' where the name is its unit.

    >>> setting("rpm", 3000, "rpm"), setting("T_1", 600, "N m"), setting("F_m", 0.1, "1")
    ('3000 rpm', 'T_1 = 600 N m', 'F_m = 0.1')
    """
    shown = quantity(value, unit, spec)
    return shown if name == unit_text(unit) or not name else f"{name} = {shown}"


def span(name: str, low: float, high: float, unit: str, spec: str = "g") -> str:
    """A range of a setting: '100..10000 rpm', 'Omega 0.1..2'.

    >>> span("rpm", 100, 10000, "rpm"), span("Omega", 0.1, 2, "1")
    ('100..10000 rpm', 'Omega 0.1..2')
    """
    shown = unit_text(unit)
    text = f"{format(low, spec)}..{format(high, spec)}" + (f" {shown}" if shown else "")
    return text if name == shown or not name else f"{name} {text}"
