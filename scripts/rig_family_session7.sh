#!/usr/bin/env bash
# The full rig-family grid (docs/reproduction.md, "The family of seed rigs"): the 27 rigs of
# `--grid full` (d = 9/10/11 mm × D = 70/75/80 mm × w = 20/25/30 mm), gravity on and off, full
# fidelity. The five rigs of the small grid were run in session 4; their rows are the base of
# family.csv and only the shipped rig is rerun (as a check that the current code gives the same
# counts). Order: gravity on for every rig, then gravity off, then the overhang rigs (--quick) and
# the shipped rig from rest. CPU seconds of each batch from /usr/bin/time in OUT/*.time.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/rig-family-full}
EX=${EX:-target/release/examples/rig_family}
mkdir -p "$OUT/runs"
[ -f "$OUT/family.csv" ] || cp docs/figures/rig_family.csv "$OUT/family.csv"
small="d10_D75_w25 d9_D75_w25 d11_D75_w25 d10_D75_w20 d10_D75_w30"
tags() { # $1 = g|nog: the full grid's tags without the small grid's
  local out=()
  for d in 9 10 11; do for D in 70 75 80; do for w in 20 25 30; do
    local r="d${d}_D${D}_w${w}"
    case " $small " in *" $r "*) ;; *) out+=("${r}_$1_linear") ;; esac
  done; done; done
  local IFS=,; echo "${out[*]}"
}
step() { local name=$1; shift; /usr/bin/time -f "%U user %S sys %e wall" -o "$OUT/$name.time" "$EX" "$@"; }
step shipped-check --grid small --append --only d10_D75_w25_g_linear --out "$OUT/check"
step full-g --grid full --append --only "$(tags g)" --out "$OUT"
step full-nog --grid full --append --only "$(tags nog),d10_D75_w30_nog_linear" --out "$OUT"
step overhang --grid overhang --quick --only d10_D75_w25_o30_g_linear,d10_D75_w25_o30_nog_linear,d10_D75_w25_o60_g_linear,d10_D75_w25_o60_nog_linear --out "$OUT/overhang"
step rest --grid small --append --only d10_D75_w25_g_rest --out "$OUT"
echo done
# The small grid's other four rigs again with the current code (the shipped rig's check gave
# 22/50 where session 4's row has 23/50: one C1-λ verdict moved since), into OUT/small-rerun.
mkdir -p "$OUT/small-rerun/runs"
head -1 docs/figures/rig_family.csv > "$OUT/small-rerun/family.csv"
rerun=""
for r in d9_D75_w25 d11_D75_w25 d10_D75_w20 d10_D75_w30; do rerun="$rerun,${r}_g_linear,${r}_nog_linear"; done
step small-rerun --grid small --append --only "d10_D75_w25_nog_linear$rerun" --out "$OUT/small-rerun"
echo done-rerun
