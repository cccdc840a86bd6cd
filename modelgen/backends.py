"""The backends a Model calls its generated functions through: the compiled generated C, bound
with ctypes from the interfaces model.json records (`Kernel`, `CBackend`), or the serialised
CasADi Functions (`CasadiBackend`)."""

from __future__ import annotations

import ctypes
import math
import warnings
from collections.abc import Mapping
from types import MappingProxyType as frozen
from typing import Any

import casadi
import numpy as np

from modelgen import build
from modelgen.errors import BuildError, GeneratedFilesError
from modelgen.kernel_interface import KernelArgument, KernelInterface
from modelgen.manifest import GeneratedModel


class Kernel:
    """A generated C function bound from its recorded interface (`KernelInterface`): ctypes
    argtypes and restype come from model.json, and a call names its arguments,
    `kernel(X0=X0, p=p, steps=96, ...)`, numpy arrays checked for element type, contiguity,
    writability (outputs) and length before the C sees them. `cfunction` is the bare ctypes one."""

    def __init__(self, lib: ctypes.CDLL, interface: KernelInterface):
        self.interface = interface
        self.cfunction = lib[interface.c_symbol]
        self.cfunction.restype = None if interface.restype is None else getattr(ctypes, interface.restype)
        self.cfunction.argtypes = [getattr(ctypes, a.ctype) for a in interface.arguments]

    def __call__(self, **values):
        interface = self.interface
        unknown = set(values) - {a.name for a in interface.arguments}
        missing = [a.name for a in interface.arguments if a.name not in values]
        if unknown or missing:
            raise TypeError(f"{interface.c_symbol}: unknown arguments {sorted(unknown)}, missing {missing}")
        scalars = {a.name: values[a.name] for a in interface.arguments if not a.pointer}
        return self.cfunction(
            *(
                self._pass(a, values[a.name], scalars) if a.pointer else values[a.name]
                for a in interface.arguments
            )
        )

    def _pass(self, argument: KernelArgument, value, scalars: Mapping[str, Any]):
        where = f"{self.interface.c_symbol}({argument.name})"
        if value is None:
            if not argument.optional:
                raise TypeError(f"{where}: an array is required")
            return None
        if not isinstance(value, np.ndarray) or value.dtype != argument.dtype or not value.flags.c_contiguous:
            raise TypeError(f"{where}: a C-contiguous numpy array of {argument.dtype} is required")
        if argument.direction == "out" and not value.flags.writeable:
            raise TypeError(f"{where}: the output array is read-only")
        if argument.shape is not None:
            need = math.prod(int(scalars[f]) if isinstance(f, str) else f for f in argument.shape)
            if value.size < need:
                raise ValueError(f"{where}: {value.size} elements where {need} are needed")
        return value.ctypes.data


class CBackend:
    """Calls the compiled generated C through ctypes, bound from the interfaces model.json records."""

    name = "c"

    def __init__(self, generated: GeneratedModel):
        source = (generated.root / generated.c_source).read_text()
        header = (generated.root / generated.c_header).read_text()
        if generated.input_hash not in source or generated.input_hash not in header:
            raise GeneratedFilesError(
                f"{generated.c_source} or {generated.c_header} does not match model.json: "
                "run `modelgen regenerate`"
            )
        self._source, self._headers = source, {generated.c_header: header}
        self._generated = generated
        self._lanes: tuple[int, Mapping[bool, Kernel]] | None = None
        self.library_path = build.build(
            source, generated.name, self._headers, build.scalar_flags(generated.n_meshes)
        )
        self._lib = build.load(self.library_path)
        self._functions = {
            fn.name: (Kernel(self._lib, fn.interface).cfunction, fn.shape)
            for fn in generated.functions.values()
        }
        # NAME_run_rk4, NAME_run_rk4_located, NAME_flow, NAME_rhs_batch, ..., called by argument name
        self.kernels = frozen({name: Kernel(self._lib, k) for name, k in generated.kernels.items()})
        self.rhs_batch = self.kernels["rhs_batch"].cfunction  # bare, for per-call benchmarks

    def lane_kernel(self, located: bool = False) -> tuple[int, Kernel]:
        """(width, NAME_run_rk4_lanes, or NAME_run_rk4_lanes_located) of the vector build for this CPU
        (`build.lane_width`: 8 lanes with AVX-512, 4 with AVX2, 1 otherwise), built once on first use."""
        if self._lanes is None:
            width = build.lane_width()
            flags = build.vector_flags(self._generated.name, width, self._generated.n_meshes)
            try:
                library = build.load(build.build(self._source, self._generated.name, self._headers, flags))
            except BuildError as exc:
                if width == 1:
                    raise
                warnings.warn(  # a compiler without these flags: the lanes run one at a time, same numbers
                    f"modelgen: the vector build of {self._generated.name} failed, so lanes run one at a time "
                    f"(same numbers, slower). Reason: {str(exc).splitlines()[0]}",
                    RuntimeWarning,
                    stacklevel=2,
                )
                width, flags = 1, build.vector_flags(self._generated.name, 1, self._generated.n_meshes)
                library = build.load(build.build(self._source, self._generated.name, self._headers, flags))
            built = int(Kernel(library, self._generated.kernels["lanes"]).cfunction())
            if built != width:
                raise BuildError(
                    f"the lane build of {self._generated.name} has {built} lanes where {width} were asked"
                )
            kernels = self._generated.kernels
            self._lanes = (
                width,
                {
                    False: Kernel(library, kernels["run_rk4_lanes"]),
                    True: Kernel(library, kernels["run_rk4_lanes_located"]),
                },
            )
        width, kernels = self._lanes
        return width, kernels[located]

    def __call__(self, name: str, *args: np.ndarray) -> np.ndarray:
        cfn, shape = self._functions[name]
        out = np.empty(shape[0] * shape[1])
        cfn(*(a.ctypes.data for a in args), out.ctypes.data)
        return out.reshape(shape) if shape[1] > 1 else out

    def rows(self, name: str, *args: np.ndarray) -> np.ndarray:
        """The function at each row: a 2-D argument gives one row to each call, a 1-D one the same
        vector to all. The C function called once a row, as `__call__` calls it (the same numbers),
        without its per-call conversions: the analyses evaluate it at thousands of rows."""
        cfn, shape = self._functions[name]
        args, count = _row_arguments(args)
        out = np.empty((count, shape[0] * shape[1]))
        bases = [a.ctypes.data for a in args]
        strides = [a.strides[0] if a.ndim == 2 else 0 for a in args]
        at, stride = out.ctypes.data, out.strides[0]
        for r in range(count):
            cfn(*(b + r * s for b, s in zip(bases, strides)), at + r * stride)
        return out.reshape(count, *shape) if shape[1] > 1 else out


class CasadiBackend:
    """Calls the serialised CasADi Functions of the generated model."""

    name = "casadi"
    fallback = False  # True where the C could not be built and this stands in for it

    def __init__(self, generated: GeneratedModel):
        self._functions = {
            fn.name: (casadi.Function.deserialize((generated.root / fn.casadi_file).read_text()), fn.shape)
            for fn in generated.functions.values()
        }

    def function(self, name: str):
        return self._functions[name][0]

    def __call__(self, name: str, *args: np.ndarray) -> np.ndarray:
        fn, shape = self._functions[name]
        out = np.asarray(fn(*args)).reshape(-1)
        return out.reshape(shape) if shape[1] > 1 else out

    def rows(self, name: str, *args: np.ndarray) -> np.ndarray:
        """The function at each row, as `CBackend.rows`: one call a row."""
        args, count = _row_arguments(args)
        return np.array([self(name, *(a[r] if a.ndim == 2 else a for a in args)) for r in range(count)])


def _row_arguments(args) -> tuple[list[np.ndarray], int]:
    """The arguments as C-contiguous float arrays and the row count their 2-D ones share."""
    args = [np.ascontiguousarray(a, dtype=float) for a in args]
    counts = {len(a) for a in args if a.ndim == 2}
    if len(counts) > 1:
        raise ValueError(f"rows: the 2-D arguments hold {sorted(counts)} rows: give them one row count")
    return args, counts.pop() if counts else 1
