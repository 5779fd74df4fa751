#!/usr/bin/env bash
# The rig-family runs of session 5 (docs/reproduction.md, "The family of seed rigs"): the
# start alone on the shipped rig (--quick), the two runs the small grid did not reach (full
# fidelity, appended to its family.csv), and right-end overhangs (--quick). Niced; CPU seconds
# of each step from /usr/bin/time in OUT/*.time.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/rig-family-s5}
EX=target/release/examples/rig_family
mkdir -p "$OUT"
step() { local name=$1; shift; /usr/bin/time -f "%U user %S sys %e wall" -o "$OUT/$name.time" nice -n 10 "$EX" "$@"; }
step starts --starts --quick --out "$OUT/starts"
mkdir -p "$OUT/small/runs"
cp docs/figures/rig_family.csv "$OUT/small/family.csv"
step small --grid small --append --only d10_D75_w30_nog_linear,d10_D75_w25_g_rest --out "$OUT/small"
step overhang --grid overhang --quick --only d10_D75_w25_o30_g_linear,d10_D75_w25_o30_nog_linear,d10_D75_w25_o60_g_linear,d10_D75_w25_o60_nog_linear --out "$OUT/overhang"
echo done
