#!/usr/bin/env bash
# Mutation record of the test suite (issue #18): each named mutation is a one-line patch applied
# to a scratch copy of the source; the targeted tests that should catch it are run; a table
# says which were caught.
#
#   scripts/mutations.sh                 # every mutation
#   scripts/mutations.sh NAME [NAME..]   # only these (names in the first column below)
#   scripts/mutations.sh --list          # the mutations and their tests
#
# Scratch: $MUT_DIR (default /tmp/audit_mut): a copy of the crate's sources and of ./target
# (so the dependencies are not rebuilt), with incremental compilation on (a one-line change
# recompiles only what it touches). Runs under `nice`. Each mutation is applied, its tests are
# built (a build failure is reported, not counted as caught), run with a timeout ($MUT_TIMEOUT s,
# default 1200; a hang counts as caught by timeout), then the file is restored. Results are
# appended to $MUT_DIR/results.tsv as they come (an interrupted run keeps its rows) and printed
# as a Markdown table at the end. The unmutated sources are checked first: a targeted test that
# fails on them would make "caught" meaningless (set MUT_SKIP_BASELINE=1 to skip).
#
# A mutation whose anchor line is no longer found (the source moved on) is reported as
# "not applied": update its anchor here.
set -u
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
MUT_DIR="${MUT_DIR:-/tmp/audit_mut}"
MUT_TIMEOUT="${MUT_TIMEOUT:-1200}"

# name ~ file ~ anchor (a substring of exactly one line; `#N` picks the N-th of several) ~
# from | to | tests (space-separated FILE or FILE::FILTER: a file tests/AREA/FILE.rs, run as
# `cargo test --test AREA FILE::FILTER`)
MUTATIONS=$(cat <<'EOF'
looseness_offset_sign~src/fault/law.rs~f0: -self.kb2 * self.clearance,~-self.kb2~self.kb2~looseness_law solver_exact::gap_law_with_offsets_matches_rk4
system_offset_sign~src/solve/system.rs~f[i] -= wi * reg.f0;~-=~+=~solver_exact::gap_law_with_offsets_matches_rk4 solver_seed_rig::no_switching_steady_state_equals_linear_unbalance_response
xi_0.05_seed_case~cases/ma2013.toml~rayleigh = { xi1 = 0.04, xi2 = 0.04~xi1 = 0.04, xi2 = 0.04~xi1 = 0.05, xi2 = 0.05~seed_rig
rayleigh_alpha_beta_swapped~src/model/assembly.rs~alpha * &model.m_rotor + beta * &model.k_shaft~alpha * &model.m_rotor + beta * &model.k_shaft~beta * &model.m_rotor + alpha * &model.k_shaft~seed_rig matrices_energy
eq7_paper_constants~src/model/assembly.rs~let alpha = PI / 15.0 * n1 * n2~PI / 15.0~60.0 / PI~seed_rig
kink_start_regime~src/solve/exact/threshold.rs~(_, 1) => Some(Entry::Above),~Entry::Above~Entry::Below~switching_linear_limit switching_saltation::start_at_rest_on_the_threshold solver_exact
regime_choice_tie~src/fault/law.rs~if s > tau || (s == tau && sd >= 0.0)~sd >= 0.0~sd < 0.0~switching_linear_limit solver_exact switching_sliding looseness_law
saltation_sign~src/solve/exact/saltation.rs~-(b.c - a.c)~-(b.c - a.c)~(b.c - a.c)~switching_saltation solver_tangent::monodromy_with_switching_matches_finite_differences
zero_one_vs_mean~src/analysis/zero_one.rs~if dev <= CONSTANT_TOL * scale.abs()~scale.abs()~mean.abs()~analysis_zero_one
truncation_nan_passes~src/linear/modal.rs~!(shift.is_nan() || shift > TRUNCATION_TOL * lambda_norm)~shift.is_nan() || ~~linear_truncation
gyroscopic_sign_linear~src/model/assembly.rs~let mut d = &self.c_rayleigh + &self.c_bearing + omega * &self.g;#1~+ omega * &self.g~- omega * &self.g~linear_analytic::disc_gyroscopic_split_matches_closed_form linear_analytic::off_centre_disc_unbalance_response
gyroscopic_sign_nonlinear~src/model/assembly.rs~let mut d = &self.c_rayleigh + &self.c_bearing + omega * &self.g;#2~+ omega * &self.g~- omega * &self.g~solver_seed_rig::no_switching_steady_state_equals_linear_unbalance_response
short_bearing_tangential_sign~src/fault/bearing_short.rs~let ft = (a * iss + b * isc) * scale;~let ft = (~let ft = -(~bearing_short
crack_opening_sign~src/fault/crack/element.rs~(BreathingLaw::Mayes, Breathing::Angle) => 0.5 * (1.0 - e[0]),~1.0 - e[0]~1.0 + e[0]~crack_jeffcott::response_breathing_is_near_the_angle_law crack_jeffcott::parametric_2x_at_half_critical crack_element
rub_friction_sign~src/fault/rub/element.rs~let a = [n[0] + mu * s * t[0], n[1] + mu * s * t[1]];~n[0] + mu~n[0] - mu~rub_element rub_jeffcott
newmark_velocity_update~src/solve/newmark.rs~self.v1[i] = self.v[i] + 0.5 * h * (self.a[i] + acc);~0.5 * h~0.45 * h~solver_newmark
EOF
)

list() {
    echo "$MUTATIONS" | while IFS='~' read -r name file anchor from to tests; do
        printf '%-30s %-32s %s\n' "$name" "$file" "$tests"
    done
}
if [ "${1:-}" = "--list" ]; then list; exit 0; fi
WANT=("$@")

# Apply (or check) one mutation with Python: exactly one line holds the anchor (or its N-th
# occurrence), and `from` is on it.
apply() { # file anchor from to -> 0 applied, 3 not found
    python3 - "$@" <<'PY'
import sys
path, anchor, frm, to = sys.argv[1:5]
nth = 1
if '#' in anchor and anchor.rsplit('#', 1)[1].isdigit():
    anchor, n = anchor.rsplit('#', 1)
    nth = int(n)
lines = open(path).read().split('\n')
hits = [i for i, l in enumerate(lines) if anchor in l]
if len(hits) < nth or (nth == 1 and len(hits) != 1 and '#' not in sys.argv[2]):
    print(f"anchor found {len(hits)} times", file=sys.stderr); sys.exit(3)
i = hits[nth - 1]
if frm not in lines[i]:
    print(f"`{frm}` not on the anchor line", file=sys.stderr); sys.exit(3)
lines[i] = lines[i].replace(frm, to, 1)
open(path, 'w').write('\n'.join(lines))
PY
}

mkdir -p "$MUT_DIR"
SRC="$MUT_DIR/src_copy"
if [ ! -d "$SRC" ]; then
    mkdir -p "$SRC"
    (cd "$ROOT" && tar cf - Cargo.toml Cargo.lock src tests cases benches examples assets python) | (cd "$SRC" && tar xf -)
fi
if [ ! -d "$MUT_DIR/target" ] && [ -d "$ROOT/target" ]; then
    echo "copying $ROOT/target (dependencies only) ..." >&2
    mkdir -p "$MUT_DIR/target"
    (cd "$ROOT/target" && tar cf - --exclude='release/examples' --exclude='release/deps/*-????????????????' .) \
        | (cd "$MUT_DIR/target" && tar xf -)
fi
export CARGO_TARGET_DIR="$MUT_DIR/target" CARGO_INCREMENTAL=1
RESULTS="$MUT_DIR/results.tsv"
[ -f "$RESULTS" ] || printf 'mutation\ttests\tcaught\tby\ttime_s\n' >"$RESULTS"

# The test binary (area) of a test file: tests/AREA/FILE.rs is module FILE of binary AREA.
area_of() { # FILE -> AREA
    local f
    f=$(ls "$ROOT"/tests/*/"$1".rs 2>/dev/null | head -1)
    [ -n "$f" ] || { echo "mutations.sh: no test file tests/*/$1.rs" >&2; echo "$1"; return; }
    basename "$(dirname "$f")"
}

# Tests of one spec list: `cargo test` argument sets, one per entry.
run_tests() { # tests... -> prints the entries that failed; status 0 if all passed
    local failed="" t file filter rc
    for t in "$@"; do
        file="${t%%::*}"
        filter=""
        [ "$file" != "$t" ] && filter="${t#*::}"
        (cd "$SRC" && timeout "$MUT_TIMEOUT" nice cargo test --release --locked -q --test "$(area_of "$file")" \
            -- "$file::$filter" >"$MUT_DIR/last_$file.log" 2>&1)
        rc=$?
        if [ $rc -eq 124 ]; then failed="$failed $t(timeout)"; elif [ $rc -ne 0 ]; then failed="$failed $t"; fi
    done
    echo "$failed"
    [ -z "$failed" ]
}

build_tests() { # tests... -> status of `cargo test --no-run`
    local args=() t
    for t in $(for t in "$@"; do area_of "${t%%::*}"; done | sort -u); do args+=(--test "$t"); done
    (cd "$SRC" && nice cargo test --release --locked -q --no-run "${args[@]}" >"$MUT_DIR/build.log" 2>&1)
}

selected() {
    [ ${#WANT[@]} -eq 0 ] && return 0
    local w
    for w in "${WANT[@]}"; do [ "$w" = "$1" ] && return 0; done
    return 1
}

if [ "${MUT_SKIP_BASELINE:-0}" != 1 ]; then
    all=$(echo "$MUTATIONS" | while IFS='~' read -r name file anchor from to tests; do
        selected "$name" && echo "$tests"; done | tr ' ' '\n' | sort -u | tr '\n' ' ')
    echo "baseline: building and running $all on the unmutated sources" >&2
    # shellcheck disable=SC2086
    build_tests $all || { echo "baseline build failed: $MUT_DIR/build.log" >&2; exit 1; }
    # shellcheck disable=SC2086
    if ! bad=$(run_tests $all); then
        echo "baseline: these fail without a mutation:$bad (see $MUT_DIR/last_*.log)" >&2
        exit 1
    fi
fi

echo "$MUTATIONS" | while IFS='~' read -r name file anchor from to tests; do
    selected "$name" || continue
    start=$(date +%s)
    cp -p "$SRC/$file" "$MUT_DIR/orig"
    if ! apply "$SRC/$file" "$anchor" "$from" "$to"; then
        printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$tests" "not applied" "-" 0 >>"$RESULTS"
        continue
    fi
    echo "mutation $name: $(diff "$MUT_DIR/orig" "$SRC/$file" | grep '^>' | sed 's/^> *//')" >&2
    # shellcheck disable=SC2086
    if ! build_tests $tests; then
        caught="build failed"; by="-"
    # shellcheck disable=SC2086
    elif by=$(run_tests $tests); then
        caught="no"; by="-"
    else
        caught="yes"
    fi
    # Restored with a fresh mtime: the next build sees the file as changed and recompiles it.
    cp "$MUT_DIR/orig" "$SRC/$file"
    printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$tests" "$caught" "${by# }" $(($(date +%s) - start)) >>"$RESULTS"
    echo "  -> $caught ${by}" >&2
done

echo
echo "| mutation | tests run | caught | failing tests | time (s) |"
echo "|---|---|---|---|---|"
tail -n +2 "$RESULTS" | while IFS=$'\t' read -r name tests caught by secs; do
    echo "| \`$name\` | $tests | $caught | $by | $secs |"
done
