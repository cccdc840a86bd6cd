"""The interface of an exported generated C function, recorded once and read without sympy.

`modelgen.emit.interface` fills these records; from them come the prototypes and the argument and
return-code prose of the generated C (NAME.h and NAME.c), the "functions" and "kernels" entries of
model.json (`as_json`), and, read back from model.json (`from_json`), the runtime's ctypes bindings
(`modelgen.backends.Kernel`). The signature is written down here and nowhere else.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

# C type -> (the ctypes type the runtime passes it as, numpy dtype of the array it points to or None)
C_TYPES: Mapping[str, tuple[str | None, str | None]] = MappingProxyType(
    {
        "const double *": ("c_void_p", "float64"),
        "double *": ("c_void_p", "float64"),
        "long *": ("c_void_p", "int64"),
        "long": ("c_long", None),
        "double": ("c_double", None),
        "int": ("c_int", None),
        "void": (None, None),
        "const char *": ("c_char_p", None),
    }
)
DIRECTIONS = ("in", "out")
RETURNS = ("void", "int", "long", "double", "const char *")  # what an exported function may return


@dataclass(frozen=True)
class KernelArgument:
    """One argument: its C type, whether the function reads or writes it (`direction`, "in" for every
    scalar), what it holds, and for a pointer its shape rule: the least number of elements it must
    hold, a product of integers and scalar arguments' names (None: no product, `description` says)."""

    name: str
    c_type: str
    direction: str
    description: str
    shape: tuple[int | str, ...] | None = ()
    optional: bool = False  # a pointer that may be NULL

    def __post_init__(self) -> None:
        if self.c_type not in C_TYPES or self.direction not in DIRECTIONS:
            raise ValueError(
                f"kernel argument {self.name!r}: C type {self.c_type!r}, direction {self.direction!r}"
            )

    @property
    def pointer(self) -> bool:
        return self.c_type.endswith("*")

    @property
    def ctype(self) -> str:
        """The ctypes type name the runtime binds it as."""
        return C_TYPES[self.c_type][0] or ""

    @property
    def dtype(self) -> str | None:
        """A pointer's element type (numpy name); None for a scalar."""
        return C_TYPES[self.c_type][1]

    def declaration(self) -> str:
        if self.pointer:
            return f"{self.c_type}restrict {self.name}"
        return f"{self.c_type} {self.name}"

    def shape_text(self) -> str:
        """The shape rule as the C prose writes it: "[n_record*10]" ("" for a scalar or no rule)."""
        return f"[{'*'.join(str(f) for f in self.shape)}]" if self.shape else ""

    def as_json(self) -> dict:
        return {
            "name": self.name,
            "c_type": self.c_type,
            "ctype": self.ctype,
            "dtype": self.dtype,
            "direction": self.direction,
            "description": self.description,
            "shape": None if self.shape is None else list(self.shape),
            "optional": self.optional,
        }

    @staticmethod
    def from_json(info: Mapping[str, Any]) -> KernelArgument:
        shape = info["shape"]
        return KernelArgument(
            info["name"],
            info["c_type"],
            info["direction"],
            info["description"],
            None if shape is None else tuple(shape),
            info["optional"],
        )


@dataclass(frozen=True)
class KernelInterface:
    """One exported C function: `c_symbol`(arguments) -> `returns`, with the meaning of each code an
    int function returns."""

    name: str
    c_symbol: str
    description: str
    arguments: tuple[KernelArgument, ...]
    returns: str = "void"
    return_codes: tuple[tuple[int, str], ...] = ()  # (code, meaning)

    def __post_init__(self) -> None:
        if self.returns not in RETURNS:
            raise ValueError(f"kernel {self.name!r}: return type {self.returns!r}")

    @property
    def restype(self) -> str | None:
        """The ctypes type name of the result (None: void)."""
        return C_TYPES[self.returns][0]

    @property
    def codes(self) -> Mapping[int, str]:
        """code -> meaning, for the caller's messages."""
        return MappingProxyType(dict(self.return_codes))

    def prose(self) -> tuple[str, ...]:
        """The lines of prose the generated C writes above the function: what it does, each argument
        (direction, name, description, shape rule) and each return code."""
        lines = [f"{self.c_symbol}: {self.description}."]
        for a in self.arguments:
            extra = " ".join(t for t in (a.shape_text(), "(may be NULL)" if a.optional else "") if t)
            lines.append(f"  {a.direction:<4} {a.name:<12} {a.description}{' ' + extra if extra else ''}")
        lines += [f"  returns {code}: {meaning}" for code, meaning in self.return_codes]
        return tuple(lines)

    def prototype(self, width: int = 110) -> str:
        """The C declarator, its arguments wrapped under the opening parenthesis past `width` columns."""
        head = f"{self.returns}{'' if self.returns.endswith('*') else ' '}{self.c_symbol}("
        parts = [a.declaration() for a in self.arguments] or ["void"]
        lines, line = [], head
        for i, part in enumerate(parts):
            text = part + (", " if i + 1 < len(parts) else ")")
            if line != head and line.strip() and len(line) + len(text.rstrip()) > width:
                lines.append(line.rstrip())
                line = " " * len(head)
            line += text
        return "\n".join(lines + [line])

    def as_json(self) -> dict:
        return {
            "name": self.name,
            "c_symbol": self.c_symbol,
            "description": self.description,
            "returns": self.returns,
            "restype": self.restype,
            "arguments": [a.as_json() for a in self.arguments],
            "return_codes": [{"code": c, "meaning": m} for c, m in self.return_codes],
        }

    @staticmethod
    def from_json(info: Mapping[str, Any]) -> KernelInterface:
        return KernelInterface(
            info["name"],
            info["c_symbol"],
            info["description"],
            tuple(KernelArgument.from_json(a) for a in info["arguments"]),
            info["returns"],
            tuple((int(c["code"]), c["meaning"]) for c in info["return_codes"]),
        )
