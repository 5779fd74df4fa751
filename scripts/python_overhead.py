#!/usr/bin/env python3
"""Python overhead on a 1000-revolution `simulate` against the binary, in CPU seconds.

    python scripts/python_overhead.py [REPEATS] [REVS]      # the venv with rotorfault installed

The same run three ways, interleaved REPEATS times (default 7) so that drifting load hits all
alike; each is a separate child process, measured by the kernel's accounting of that process
(user + sys CPU seconds of the child and its threads, `os.wait4`), which a loaded machine
disturbs much less than wall time:

- `binary`: `rotorfault simulate CASE --revs N --json > /dev/null` (process start, case
  loading, the run, JSON printing);
- `python call`: inside one Python process, the CPU time of
  `rf.load_case(CASE).simulate(revs=N)` alone (`time.process_time`, all threads), the arrays
  of the whole record included: what calling from a notebook costs;
- `python process`: a whole `python -c "import rotorfault; ...simulate..."` process
  (interpreter start and the numpy import included).

Prints each list and its median, the overheads of the medians against the binary's, and the
verdict against the 5 % target. Both use the CLI's defaults (`--reduce auto`: checked by
comparing the `model` field of the two outputs).
"""

import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
SEED = ROOT / "cases" / "ma2013.toml"
BIN = pathlib.Path(os.environ.get("ROTORFAULT_BIN", ROOT / "target" / "release" / "rotorfault"))
N = int(sys.argv[1]) if len(sys.argv) > 1 else 7
REVS = int(sys.argv[2]) if len(sys.argv) > 2 else 1000

CALL = f"""
import time, json, rotorfault as rf
t = time.process_time()
run = rf.load_case({str(SEED)!r}).simulate(revs={REVS})
dt = time.process_time() - t
assert run["time_s"].shape[0] >= {REVS} * 2
print(json.dumps({{"cpu_s": dt, "model": run["model"]["kind"]}}))
"""


def child_cpu(argv):
    """(user + sys CPU seconds of the finished child, its stdout text). The output goes to a
    file, not a pipe: the child must not block on a full pipe while we wait for it."""
    with tempfile.TemporaryFile() as f:
        p = subprocess.Popen(argv, stdout=f, stderr=subprocess.DEVNULL)
        _, status, ru = os.wait4(p.pid, 0)
        code = os.waitstatus_to_exitcode(status)
        if code != 0:
            sys.exit(f"{argv[0]} failed with exit {code}")
        f.seek(0)
        return ru.ru_utime + ru.ru_stime, f.read().decode()


def main():
    binary, call, process = [], [], []
    kinds = set()
    for i in range(N):
        b, out = child_cpu([str(BIN), "simulate", str(SEED), "--revs", str(REVS), "--json"])
        kinds.add(("binary", json.loads(out)["model"]["kind"]))
        binary.append(b)
        pcpu, out = child_cpu([sys.executable, "-c", CALL])
        rec = json.loads(out.strip().splitlines()[-1])
        kinds.add(("python", rec["model"]))
        call.append(rec["cpu_s"])
        process.append(pcpu)
        print(f"round {i + 1}/{N}: binary {b:.3f} s, python call {rec['cpu_s']:.3f} s, "
              f"python process {pcpu:.3f} s", flush=True)
    models = {k for _, k in kinds}
    if len(models) != 1:
        sys.exit(f"the two ran different models: {sorted(kinds)}")
    mb = statistics.median(binary)
    print(f"\n{REVS} revolutions of {SEED.name}, model {models.pop()}, load average "
          f"{os.getloadavg()[0]:.1f}, {time.strftime('%Y-%m-%d %H:%M')}")
    for name, xs in [("binary", binary), ("python call", call), ("python process", process)]:
        m = statistics.median(xs)
        extra = "" if xs is binary else f"  overhead {100 * (m - mb) / mb:+.1f} %"
        print(f"{name:15s} median {m:.3f} s CPU  {sorted(round(x, 3) for x in xs)}{extra}")
    over = 100 * (statistics.median(call) - mb) / mb
    print(f"target < 5 % (python call against binary): {'met' if over < 5 else 'NOT met'}")


if __name__ == "__main__":
    main()
