#!/usr/bin/env bash
# Reduced (--reduce auto) and full (--reduce off) models side by side: the whole-run benchmarks
# of docs/performance.md, "Reduced models". Usage: scripts/bench_reduce.sh [quick]
# ("quick" skips the 400-speed sweep and the full-fidelity reproduction). Read the user seconds
# on a loaded machine. `scripts/bench_reduce.sh callgrind [REVS]` instead counts the instructions
# of the reduced seed-rig run (valgrind; deterministic whatever the load; default 200 rev).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bins --examples
if [ "${1:-}" = callgrind ]; then
    out="$(mktemp -d)/cg.out"
    valgrind --tool=callgrind --callgrind-out-file="$out" target/release/rotorfault simulate \
        cases/ma2013.toml --speed 1680 --revs "${2:-200}" --transient 0 --no-lyapunov \
        --no-floquet --json >/dev/null 2>&1
    callgrind_annotate --inclusive=yes "$out" | grep -E 'PROGRAM TOTALS|run_exact \[|reduce::choose \[|ExactStepper::dof \[|search::refine \[|Signatures::compute \['
    exit 0
fi
T() { /usr/bin/time -f "  %e s wall, %U s user" "$@"; }
for r in auto off; do
    echo "== [$r] seed rig, lambda = 4, 1680 r/min, 1000 rev x 256, exact, whole simulate process"
    T target/release/rotorfault simulate cases/ma2013.toml --speed 1680 --revs 1000 --transient 0 \
        --no-lyapunov --no-floquet --reduce "$r" --json | grep -E '"kind"|"coordinates"|"certified_error"'
    echo "== [$r] same, implicit integrator (rtol 1e-6)"
    T target/release/rotorfault simulate cases/ma2013.toml --speed 1680 --revs 1000 --transient 0 \
        --no-lyapunov --no-floquet --method implicit --reduce "$r" --json | grep -E '"kind"'
    echo "== [$r] breakdown (model, reduction + certificate, propagator, run)"
    target/release/examples/reduce_timing 1680 1000 "$r"
    echo "== [$r] reproduce ma2013 --quick"
    T target/release/rotorfault reproduce ma2013 --quick --reduce "$r" --out "$(mktemp -d)/q" | tail -1
done
if [ "${1:-}" != quick ]; then
    for r in auto off; do
        echo "== [$r] 400-speed bifurcation sweep (500 + 200 rev, 2 threads)"
        T target/release/rotorfault sweep cases/ma2013.toml --param speed_rpm=840:10080:400 \
            --revs 200 --transient 500 --no-lyapunov --no-floquet --reduce "$r" \
            --out "$(mktemp -d)/s" >/dev/null
        echo "== [$r] reproduce ma2013 (full fidelity)"
        T target/release/rotorfault reproduce ma2013 --reduce "$r" --out "$(mktemp -d)/f" | tail -1
    done
fi
