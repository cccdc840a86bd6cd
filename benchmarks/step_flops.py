"""The lane step's arithmetic, counted from the generated C: floating-point operations per
trajectory-step of the face gear's plain lane kernel (its right-hand side four times, the RK4
combinations, the recorded periods' deflection, force and statistics), the ns per trajectory-step
measured beside it, and what that is of the core's peak. Issue 24 asked for the step's flops and
instruction mix (`perf stat` where the machine has hardware counters: a VM often has none, so the
count is taken from the code).

Asserts nothing. Run: python benchmarks/step_flops.py [--steps 256] [--periods 40] [--runs 64]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

import modelgen
from modelgen.resources import generated_dir
from timing import bare_lanes, best  # benchmarks/timing.py, beside this script

OPERATORS = re.compile(r"(?<![eE])[-+*/]")  # a binary or unary arithmetic operator (not an exponent's sign)


def _body(source: str, function: str) -> list[str]:
    """The lines of a generated function's body that compute (its const and its output lines)."""
    start = source.index(f"INLINE void {function}(")
    end = source.index("\n}\n", start)
    return [
        line
        for line in source[start:end].splitlines()
        if ("const double cse" in line or re.search(r"^\s+d?X?\w*\[\d+ \* L \+ l\] = ", line))
        and "= X[" not in line
    ]


def _flops(lines: list[str]) -> int:
    """Arithmetic operators outside subscripts (c[2 * cs + l * ls] is an address, not a flop), less
    the unary minus of a negated operand (-delta), which is a sign flip."""
    count = 0
    for line in lines:
        expression = line.split("=", 1)[1]
        expression = re.sub(r"\[[^\]]*\]", "", expression)
        count += len(OPERATORS.findall(expression)) - len(re.findall(r"[(<>?:]\s*-", expression))
    return count


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=256)
    ap.add_argument("--periods", type=int, default=40)
    ap.add_argument("--runs", type=int, default=64)
    args = ap.parse_args()
    source = (generated_dir() / "facegear" / "facegear.c").read_text()
    n = 10
    rhs = _flops(_body(source, "facegear_rhs_c_lanes"))
    deflection = _flops(_body(source, "facegear_mesh_deflection_c_lanes"))
    force = _flops(_body(source, "facegear_mesh_force_c_lanes"))
    # RK4: three stage states X + a h k (a h once per lane: 2 flops a state), the update
    # X + (h / 6)(k1 + 2 k2 + 2 k3 + k4) (h / 6 once: 7 flops a state)
    combination = 3 * 2 * n + 7 * n
    statistics = 6 + 4  # four sums (two of them of squares), four extremes (comparisons, counted as flops)
    plain = 4 * rhs + combination
    recorded = plain + deflection + force + statistics
    print("facegear (unmodified), the plain lane kernel's step, counted from generated/facegear/facegear.c:")
    print(f"  right-hand side {rhs} flops (x4 = {4 * rhs}), RK4 combinations {combination}")
    print(
        f"  a transient step {plain} flops; a recorded one {recorded} "
        f"(deflection {deflection}, force {force}, statistics {statistics})"
    )

    model = modelgen.load_model(case="unmodified", backend="c")
    width = model.backend.lane_kernel()[0]
    speeds = np.linspace(2000.0, 9000.0, args.runs)
    fastest = best(bare_lanes(model, speeds, args.steps, args.periods), repeat=5)
    ns = fastest / (args.runs * args.steps * args.periods) * 1e9
    gflops = plain / ns
    print(
        f"  measured: {ns:.2f} ns a trajectory-step ({width} lanes, best of 5): {gflops:.1f} GFlop/s on one core"
    )
    try:
        mhz = max(
            float(x.split(":")[1])
            for x in Path("/proc/cpuinfo").read_text().splitlines()
            if x.startswith("cpu MHz")
        )
    except (OSError, ValueError):
        mhz = float("nan")
    peak = 2 * width * mhz / 1e3  # two vector add/mul ports of `width` doubles, no FMA in this build
    print(
        f"  the core's peak without FMA: 2 ports x {width} doubles x {mhz / 1e3:.2f} GHz (nominal) = "
        f"{peak:.1f} GFlop/s: {100 * gflops / peak:.0f} %"
    )
    probe = subprocess.run(
        ["perf", "stat", "-x,", "-e", "instructions,cycles", sys.executable, "-c", "pass"],
        capture_output=True, text=True,
    )  # fmt: skip
    counted = [line for line in probe.stderr.splitlines() if "instructions" in line or "cycles" in line]
    print(
        f"  perf stat's hardware counters here: {'; '.join(counted) or probe.stderr.strip()[:200] or 'none'}"
    )


if __name__ == "__main__":
    main()
