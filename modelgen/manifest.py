"""What a generated model's model.json says, read without sympy: the names and orders of its
states, inputs and parameters, its generated functions, and the recorded interfaces of its
exported C functions (`modelgen.kernel_interface.KernelInterface`, which `modelgen.emit.interface`
fills and this module reads back)."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType as frozen
from typing import Any

from modelgen.declared_values import DeclaredParameter
from modelgen.errors import GeneratedFilesError
from modelgen.kernel_interface import KernelArgument as KernelArgument  # re-exported: the runtime's name
from modelgen.kernel_interface import KernelInterface
from modelgen.resources import generated_dir


@dataclass(frozen=True)
class GeneratedFunction:
    name: str
    c_symbol: str
    arguments: tuple[str, ...]
    output: str
    shape: tuple[int, int]
    casadi_file: str
    interface: KernelInterface


@dataclass(frozen=True)
class GeneratedMesh:
    """One mesh of a generated model, in the order of the kernels' per-mesh outputs."""

    name: str
    description: str = "displacement along the line of action"
    unit: str = "m"
    stiffness: str | None = None  # its stiffness input
    backlash: bool = True


@dataclass(frozen=True)
class GeneratedModel:
    """What generated/NAME/model.json says: names and orders of the generated code."""

    name: str
    title: str
    input_hash: str
    root: Path
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    parameters: tuple[str, ...]
    mesh_coordinate: str
    c_source: str
    functions: Mapping[str, GeneratedFunction]
    kernels: Mapping[str, KernelInterface]  # the other exported C functions: run_rk4, flow, rhs_batch, ...
    c_header: str
    mesh_unit: str = "m"
    mesh_stiffness: str | None = None  # the input that is the mesh spring's stiffness
    state_units: tuple[str, ...] = ()
    declared: tuple[DeclaredParameter, ...] = ()
    input_series: Mapping[str, Any] = field(
        default_factory=dict
    )  # name -> {mean, cos, sin} of declared inputs
    drive: Mapping[str, Any] = field(default_factory=dict)
    input_signs: Mapping[str, str] = field(default_factory=dict)  # name -> sign, as the model file declares
    meshes: tuple[GeneratedMesh, ...] = ()  # every mesh (one: the mesh coordinate's)
    # the model file's [reference]: {label, note, natural_frequencies_hz}, or None
    reference: Mapping[str, Any] | None = None

    @property
    def n_meshes(self) -> int:
        return max(len(self.meshes), 1)

    @property
    def mesh_names(self) -> tuple[str, ...]:
        """The meshes' names in the kernels' order (a model.json from before the list of meshes:
        its one mesh, by its coordinate's name)."""
        return tuple(m.name for m in self.meshes) or (self.mesh_coordinate,)

    @staticmethod
    def read(name: str | Path, root: Path | None = None) -> "GeneratedModel":
        """A shipped model by name (in generated/, or `root`), or any generated model by its folder
        (what `modelgen regenerate --model FILE --out DIR` wrote: DIR/NAME, holding model.json)."""
        if isinstance(name, Path) or (
            isinstance(name, str) and ("/" in name or "\\" in name or name in (".", ".."))
        ):
            root = Path(name)
            if not (root / "model.json").is_file():
                raise GeneratedFilesError(
                    f"model {str(name)!r} is refused: no model.json in that folder (a generated model's "
                    "folder is what `modelgen regenerate --out DIR` writes as DIR/NAME)"
                )
        elif not isinstance(name, str) or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise GeneratedFilesError(
                f"model name {name!r} is refused: a generated model's name is an identifier "
                "(letters, digits, _), such as facegear, facegear8 or spur, or a path to a "
                "generated model's folder"
            )
        else:
            root = (root or generated_dir()) / name
        try:
            info = json.loads((root / "model.json").read_text())
        except FileNotFoundError:
            raise GeneratedFilesError(
                f"no generated model '{name}' in {root.parent}: run `modelgen regenerate`"
            ) from None
        functions = {
            f["name"]: GeneratedFunction(
                f["name"],
                f["c_symbol"],
                tuple(f["arguments"]),
                f["output"],
                tuple(f["shape"]),
                f["casadi"],
                KernelInterface.from_json(f["interface"]),
            )
            for f in info["functions"]
        }
        kernels = frozen({k["name"]: KernelInterface.from_json(k) for k in info["kernels"]})
        return GeneratedModel(
            name=info["name"],
            title=info["title"],
            input_hash=info["input_hash"],
            root=root,
            states=tuple(s["name"] for s in info["states"]),
            inputs=tuple(s["name"] for s in info["inputs"]),
            parameters=tuple(s["name"] for s in info["parameters"]),
            mesh_coordinate=info["mesh_coordinate"],
            mesh_stiffness=info.get("mesh_stiffness"),
            c_source=info["c_source"],
            functions=functions,
            kernels=kernels,
            c_header=info["c_header"],
            mesh_unit=next(
                (st["unit"] for st in info["states"] if st["name"] == info["mesh_coordinate"]), "m"
            ),
            state_units=tuple(st["unit"] for st in info["states"]),
            declared=tuple(
                DeclaredParameter(
                    q["name"],
                    q["description"],
                    q["unit"],
                    q.get("sign", "real"),
                    q.get("default"),
                    None if q.get("range") is None else tuple(q["range"]),
                )
                for q in info["parameters"]
            ),
            input_series=frozen({q["name"]: q["series"] for q in info["inputs"] if q.get("series")}),
            drive=frozen(info["drive"]),
            input_signs=frozen({q["name"]: q.get("sign", "real") for q in info["inputs"]}),
            meshes=tuple(
                GeneratedMesh(m["name"], m["description"], m["unit"], m["stiffness"], bool(m["backlash"]))
                for m in info.get("meshes", ())
            ),
            reference=None if info.get("reference") is None else frozen(info["reference"]),
        )
