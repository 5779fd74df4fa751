#!/usr/bin/env python3
"""Python overhead on a 1000-revolution `simulate` against the binary (docs/performance.md).

    python python/bench/overhead.py [REPEATS]

Alternates the two (binary first) so that drifting machine load hits both alike; reports the
median wall time of each, the binary's including process start, case loading and JSON printing,
Python's including the numpy arrays of the whole record.
"""

import pathlib
import statistics
import subprocess
import sys
import time

import rotorfault as rf

ROOT = pathlib.Path(__file__).resolve().parents[2]
SEED = ROOT / "cases" / "ma2013.toml"
BIN = ROOT / "target" / "release" / "rotorfault"
N = int(sys.argv[1]) if len(sys.argv) > 1 else 3

binary, python = [], []
for _ in range(N):
    t = time.perf_counter()
    subprocess.run([BIN, "simulate", SEED, "--revs", "1000", "--json"], check=True,
                   stdout=subprocess.DEVNULL)
    binary.append(time.perf_counter() - t)
    t = time.perf_counter()
    run = rf.load_case(SEED).simulate(revs=1000)
    python.append(time.perf_counter() - t)
    assert run["time_s"].shape == (1000 * 256,)
b, p = statistics.median(binary), statistics.median(python)
print(f"binary {b:.2f} s {sorted(round(x, 2) for x in binary)}")
print(f"python {p:.2f} s {sorted(round(x, 2) for x in python)}")
print(f"overhead {100 * (p - b) / b:+.1f} %")
