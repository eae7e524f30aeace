#!/usr/bin/env bash
# ablation.toml --smoke end to end, as CI runs it on a fresh machine: demos, five
# cells, the tables; then a second call served entirely from the cache.
set -euo pipefail
gambench="$1"
experiment="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Killing a run stops its cells too, and keeps what was finished (the demo sets).
"$gambench" run "$experiment" --smoke --jobs 2 --cache "$work/cache" --results "$work/results" \
  > /dev/null 2> "$work/killed.err" &
parent=$!
for _ in $(seq 1 600); do
  pgrep -f "cell .*--cache $work/cache" > /dev/null && break
  sleep 0.2
done
pgrep -f "cell .*--cache $work/cache" > /dev/null || { echo "no cell started"; cat "$work/killed.err"; exit 1; }
kill -TERM "$parent"
wait "$parent" || true
sleep 1
if pgrep -f "cell .*--cache $work/cache" > /dev/null; then echo "cells outlived the killed run"; exit 1; fi
[ "$(ls "$work/cache/demos"/*.hdf5 | wc -l)" = 4 ] || { echo "demo sets lost"; exit 1; }

"$gambench" run "$experiment" --smoke --jobs 2 --cache "$work/cache" --results "$work/results" \
  > "$work/first.out" 2> "$work/first.err" || { cat "$work/first.err"; exit 1; }
if grep -q "collecting" "$work/first.err"; then echo "the resumed run collected demos again"; exit 1; fi
table="$work/results/ablation-smoke/table.md"
test -f "$table" || { echo "no $table"; exit 1; }
for f in table.csv episodes.jsonl.gz report.json experiment.json; do
  test -s "$work/results/ablation-smoke/$f" || { echo "missing $f"; exit 1; }
done
grep -q "SMOKE RUN" "$table" || { echo "table does not say it is a smoke run"; exit 1; }

# Structure: header with the four tasks and Average, one row per variant of the file,
# each labelled as the file labels it, every cell with n > 0.
variants="$(grep -c '^\[\[variant\]\]' "$experiment")"
header="$(grep -m1 '^| Variant |' "$table")"
[ "$header" = "| Variant | put_spoon | put_carrot | stack_block | put_eggplant | Average |" ] ||
  { echo "unexpected header: $header"; exit 1; }
rows="$(awk '/^\| Variant \|/{n++} n==1 && /^\| /' "$table" | grep -v -e '^| Variant' -e '^| ---')"
[ "$(echo "$rows" | wc -l)" = "$variants" ] || { echo "expected $variants rows:"; echo "$rows"; exit 1; }
while IFS= read -r label; do
  echo "$rows" | grep -qF "| $label |" || { echo "row $label missing"; exit 1; }
done < <(sed -n 's/^label = "\(.*\)"$/\1/p' "$experiment")
if echo "$rows" | grep -qE '\((0)\)|missing'; then echo "a cell has n = 0:"; echo "$rows"; exit 1; fi
[ "$(echo "$rows" | grep -oE '\([0-9]+\)' | wc -l)" = "$((variants * 5))" ] ||
  { echo "expected $((variants * 5)) cells with a trial count"; exit 1; }
grep -q "Paired exact McNemar" "$table" || { echo "no McNemar table"; exit 1; }

# Second call: every cell comes from the cache, nothing is trained or collected; a
# cell file of another plan leaves the results directory.
echo '{}' > "$work/results/ablation-smoke/cells/gam-s9-0000000000000000.json"
"$gambench" run "$experiment" --smoke --jobs 2 --cache "$work/cache" --results "$work/results" \
  > "$work/second.out" 2> "$work/second.err"
grep -q "$variants/$variants cells already finished (cache)" "$work/second.err" || { cat "$work/second.err"; exit 1; }
if grep -q "collecting" "$work/second.err"; then echo "second run collected demos again"; exit 1; fi
cmp <(sed '/^Commit/d' "$table") <(sed '/^Commit/d' "$work/results/ablation-smoke/table.md")
[ ! -e "$work/results/ablation-smoke/cells/gam-s9-0000000000000000.json" ] || { echo "a stale cell stayed"; exit 1; }
[ "$(ls "$work/results/ablation-smoke/cells" | wc -l)" = "$variants" ] || { echo "expected the $variants planned cells"; exit 1; }

# report rebuilds the same table from the results directory alone.
cp "$table" "$work/table.before"
rm -rf "$work/cache"
"$gambench" report "$work/results/ablation-smoke" > /dev/null
cmp <(sed '/^Commit/d' "$work/table.before") <(sed '/^Commit/d' "$table")
echo "pipeline smoke ok"
