#!/usr/bin/env python3
"""Print the ROSS-vs-rotorfault table of docs/validation.md from the committed fixtures.

Needs the rotorfault Python package (pip install ./python), not ROSS: ROSS's values are in
tests/fixtures/ross/NAME.json (written by scripts/ross_fixtures.py with ROSS 2.3.0).
"""

import json
import math
import pathlib
import sys

import rotorfault as rf

FIX = pathlib.Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "ross"

for name in sys.argv[1:] or ["rotor_example", "hollow_cross_coupled", "speed_dependent",
                            "compressor_example"]:
    case = rf.from_ross(FIX / f"{name}.toml")
    ref = json.loads((FIX / f"{name}.json").read_text())
    print(f"\n**{name}** (ROSS {ref['ross_version']}):\n")
    print("| speed (r/min) | mode | f ROSS (Hz) | f rotorfault (Hz) | rel. diff | δ ROSS | δ rotorfault |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    worst = 0.0
    for s in ref["speeds"]:
        # rotorfault's `modal` lists the resonant modes (damping ratio < 0.5); ROSS lists all.
        pairs = [(f, d) for f, d in zip(s["frequency_hz"], s["log_decrement"])
                 if d / math.hypot(2 * math.pi, d) < 0.5]
        ours = case.modal(s["speed_rpm"], modes=len(pairs))["modes"]
        for k, (f, d) in enumerate(pairs):
            e = abs(ours[k]["frequency_hz"] - f) / f
            worst = max(worst, e)
            print(f"| {s['speed_rpm']:.0f} | {k + 1} | {f:.6f} | {ours[k]['frequency_hz']:.6f} | "
                  f"{e:.1e} | {d:.4g} | {ours[k]['log_decrement']:.4g} |")
    print(f"\nLargest relative difference of the natural frequencies: {worst:.1e}")
