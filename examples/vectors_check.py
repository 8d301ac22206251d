#!/usr/bin/env python3
"""A project outside Rust checking its own GGX D against refshade's golden vectors.

    refshade vectors d_ggx --out d_ggx.csv
    python3 vectors_check.py d_ggx.csv

Standard library only. Every row the file says is owed a result within the tolerance must
be within max(ulp * ULP(reference), abs) of the f64 reference; rows owed a finite result
must be finite; rows with a NaN or infinite input are owed nothing. Exit status 1 on the
first failure, with the row.
"""
import csv
import math
import sys


def d_ggx(n_dot_h, alpha):
    """The function under test: GGX D with the catalogue's clamps, in double precision."""
    x = min(max(n_dot_h, 0.0), 1.0)
    a = min(max(alpha, 1e-8), 1.0)
    a2 = a * a
    denom = (1.0 - x) * (1.0 + x) + x * x * a2
    return a2 / (math.pi * denom * denom)


def ulp_f32(x):
    """The spacing of f32 values at |x|, 2^-149 below the smallest normal."""
    x = abs(x)
    if x < 2.0 ** -126:
        return 2.0 ** -149
    return 2.0 ** (math.floor(math.log2(x)) - 23)


def main(path):
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    tolerance = None
    with open(path) as f:
        for line in f:
            # "# tolerance: 8 ulp (f32 on a CPU); ..." or "8 ulp or 2e-5 absolute (...)"
            if line.startswith("# tolerance: "):
                words = line[len("# tolerance: "):].split()
                ulps = float(words[0])
                abs_bound = float(words[3]) if words[2] == "or" else 0.0
                tolerance = (ulps, abs_bound)
    rows = 0
    for row in csv.DictReader(lines):
        got = d_ggx(float(row["n_dot_h"]), float(row["alpha"]))
        want = float(row["result"])
        rows += 1
        if row["owed"] == "nothing":
            continue
        if row["owed"] == "finite":
            ok = math.isfinite(got)
        else:
            ok = abs(got - want) <= max(tolerance[0] * ulp_f32(want), tolerance[1])
        if not ok:
            print(f"{path}: {row} gives {got}", file=sys.stderr)
            return 1
    print(f"{rows} rows of {path} pass")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
