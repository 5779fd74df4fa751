"""Shared helpers: the CLI binary and the seed case."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SEED = ROOT / "cases" / "ma2013.toml"


def binary():
    b = os.environ.get("ROTORFAULT_BIN") or str(ROOT / "target" / "release" / "rotorfault")
    if not pathlib.Path(b).exists():
        pytest.skip(f"no rotorfault binary at {b} (build it: cargo build --release)")
    return b


def cli_json(*args):
    """Run the CLI with --json and return its parsed output."""
    out = subprocess.run(
        [binary(), *map(str, args), "--json"], capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout)


def cli_error(*args):
    """Run the CLI expecting a failure: (exit code, stderr)."""
    out = subprocess.run([binary(), *map(str, args)], capture_output=True, text=True)
    assert out.returncode != 0
    return out.returncode, out.stderr


def plain(v):
    """numpy arrays as lists and NaN as None (JSON's null), recursively, for comparison."""
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, float) and math.isnan(v):
        return None
    return v
