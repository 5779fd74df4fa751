#!/usr/bin/env bash
# The measured errors behind docs/validation.md (issue #18): runs tests with --nocapture and
# collects the lines they print with the stable prefix `measured:` (`eprintln!("measured: TEST
# what: value")`), so the record's numbers can be regenerated and compared.
#
#   scripts/validation_numbers.sh                       # every test file (the whole suite: long)
#   scripts/validation_numbers.sh seed_rig looseness_law   # only these `--test` targets
#
# Output: one line per measurement, `TEST_FILE: measured: ...`, sorted by test file; the raw
# log is kept in $OUT (default /tmp/validation_numbers.log). Runs under `nice`, release build.
set -u
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${OUT:-/tmp/validation_numbers.log}"
cd "$ROOT"
if [ $# -eq 0 ]; then
    set -- $(grep -l 'measured:' tests/*.rs | xargs -n1 basename | sed 's/\.rs$//')
fi
: >"$OUT"
status=0
for t in "$@"; do
    # One test thread: the lines of one test stay together.
    if ! nice cargo test --release --locked -q --test "$t" -- --nocapture --test-threads=1 \
        >"$OUT.$t" 2>&1; then
        echo "$t: FAILED (see $OUT.$t)" >&2
        status=1
        grep -h 'measured:' "$OUT.$t" | sed "s/^/$t: /" >>"$OUT"
        continue
    fi
    grep -h 'measured:' "$OUT.$t" | sed "s/^/$t: /" >>"$OUT"
    rm -f "$OUT.$t"
done
sort -s -t: -k1,1 "$OUT"
exit $status
