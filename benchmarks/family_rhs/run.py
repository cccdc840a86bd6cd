"""Compile planetary4_family.c (beside this script) against the generated planetary4 and print
the generated rhs's and the family loops' ns per call, under the scalar build's flags and under
-O3 -march=native (no FMA contraction: the same rounding as the scalar build's operations).

Asserts nothing. Run: python benchmarks/family_rhs/run.py
"""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import modelgen
from modelgen import build

HERE = Path(__file__).resolve().parent


def main() -> None:
    model = modelgen.load_model(model="planetary4")
    generated = model.generated.root
    with tempfile.TemporaryDirectory() as tmp:
        values = Path(tmp) / "p.txt"
        values.write_text(" ".join(repr(float(v)) for v in model.parameter_vector(50.0)))
        for flags in (("-O2", "-fno-tree-slp-vectorize"), ("-O3", "-march=native", "-ffp-contract=off")):
            exe = Path(tmp) / "family"
            subprocess.run(
                [
                    *build.compiler(),
                    *flags,
                    "-std=c99",
                    "-fno-trapping-math",
                    "-w",
                    f"-I{generated}",
                    str(HERE / "planetary4_family.c"),
                    "-o",
                    str(exe),
                    "-lm",
                ],
                check=True,
            )
            print(f"== {' '.join(flags)}")
            print(
                subprocess.run([str(exe), str(values)], check=True, capture_output=True, text=True).stdout,
                end="",
            )


if __name__ == "__main__":
    main()
