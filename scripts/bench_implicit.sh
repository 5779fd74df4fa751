#!/usr/bin/env bash
# Whole-run benchmarks of the implicit integrator and the run-up (docs/performance.md, issue 11).
# Usage: scripts/bench_implicit.sh [REVS]   (default 1000; CPU time is the figure to read on a
# loaded machine: /usr/bin/time prints user seconds)
set -euo pipefail
cd "$(dirname "$0")/.."
REVS=${1:-1000}
cargo build --release --locked --bins --examples
echo "== seed rig, lambda = 4, 1680 r/min, $REVS rev x 256 samples, exact"
/usr/bin/time -f "%e s wall, %U s user" target/release/rotorfault simulate cases/ma2013.toml \
    --speed 1680 --revs "$REVS" --transient 0 --no-lyapunov --no-floquet --method exact --json \
    | grep -E '"method"|wall_s'
echo "== same, implicit at rtol 1e-7, atol 1e-11 (matches exact to 3.3e-7 of the orbit)"
/usr/bin/time -f "%e s wall, %U s user" target/release/examples/implicit_stats "$REVS" 1e-7 1e-11
echo "== run-up of the seed rig 300 -> 9000 r/min at 100 r/min/s (87 s), node 19, implicit"
/usr/bin/time -f "%e s wall, %U s user" target/release/rotorfault runup cases/ma2013.toml \
    --from 300 --to 9000 --rate 100 --node 19 --json | grep -E '"steps"|wall_s'
echo "== the issue's runs (#11, #14): seed rig, 1680 r/min, $REVS rev, implicit at the default rtol 1e-6"
for red in off auto; do
    /usr/bin/time -f "--reduce $red: %e s wall, %U s user, %S s sys" target/release/rotorfault \
        simulate cases/ma2013.toml --speed 1680 --revs "$REVS" --transient 0 --method implicit \
        --reduce "$red" --no-lyapunov --no-floquet --json >/dev/null
done
echo "== dry-friction backward whirl of the rub case (#12): work counters and rejected fraction"
/usr/bin/time -f "%e s wall, %U s user" target/release/examples/implicit_stats \
    cases/jeffcott_rub.toml 2600 500 1200 linear
