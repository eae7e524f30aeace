#!/usr/bin/env bash
# A full disk names its cause ("No space left on device") and loses nothing finished:
#   - eval keeps the episodes it finished in its journal, and resumes after them once
#     there is room;
#   - collect and train leave the demo file or checkpoint already at --out untouched,
#     and no temporary behind.
# On a small tmpfs in a private mount namespace; exit 77 (skipped) where none can be made.
#   full_disk.sh GAMBENCH FIXTURE_PLUGIN_DIR
set -euo pipefail
gambench="$1"
fixture="$2"
if ! unshare -m true 2>/dev/null; then
  echo "SKIP: cannot make a private mount namespace (unshare -m) for a small file system"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$gambench" collect --task put_carrot --episodes 1 --seed 3 --image-size 16 --out "$work/demos.hdf5" > /dev/null
"$gambench" train --policy fixture_policy --data "$work/demos.hdf5" --out "$work/ck" --set horizon=4 \
  --plugin-dir "$fixture" > /dev/null
mkdir "$work/full"
unshare -m bash -euo pipefail -c '
  work="$1"; gambench="$2"; fixture="$3"
  full="$work/full"
  fail() { echo "FAIL: $1"; [ -f "$work/log" ] && cat "$work/log"; exit 1; }
  # A command that must fail on the full disk, saying why.
  refused_for_space() {
    if "$@" > "$work/log" 2>&1; then fail "$2 succeeded on a full file system"; fi
    grep -q "No space left on device" "$work/log" || fail "$2 does not name the cause"
  }
  no_temporaries() { ! ls "$full" | grep -q "\.tmp\." || fail "$1 left a temporary: $(ls "$full")"; }

  mount -t tmpfs -o size=64k none "$full"
  # eval, with about 8 kB left: room for a few of the 24 episodes.
  head -c 57344 /dev/zero > "$full/filler"
  eval_command=("$gambench" eval --policy fixture_policy --checkpoint "$work/ck" --task put_carrot
                --out "$full/ev.json" --plugin-dir "$fixture")
  refused_for_space "${eval_command[@]}"
  grep -q "episode(s) finished before are kept in it" "$work/log" || fail "eval does not name what it kept"
  kept=$(grep -c "\"episode\"" "$full/ev.json.partial" || true)
  [ "$kept" -gt 0 ] || fail "the journal holds no finished episode"
  rm "$full/filler"
  "${eval_command[@]}" --resume > "$work/log" 2>&1 || fail "resume"
  python3 -c "import json,sys; n=len(json.load(open(sys.argv[1]))[\"data\"][\"episodes\"]); sys.exit(0 if n == 24 else 1)" \
    "$full/ev.json" || fail "the resumed eval does not hold 24 episodes"
  rm "$full/ev.json"

  # collect and train over a finished demo file and checkpoint, with no room at all.
  cp "$work/demos.hdf5" "$full/demos.hdf5"
  cp -r "$work/ck" "$full/ck"
  head -c 65536 /dev/zero > "$full/filler" 2> /dev/null || true
  refused_for_space "$gambench" collect --task put_carrot --episodes 2 --seed 5 --image-size 16 --out "$full/demos.hdf5"
  cmp -s "$work/demos.hdf5" "$full/demos.hdf5" || fail "collect changed the demo file already there"
  no_temporaries collect
  refused_for_space "$gambench" train --policy fixture_policy --data "$work/demos.hdf5" --out "$full/ck" --set horizon=5 \
    --plugin-dir "$fixture"
  diff -r "$work/ck" "$full/ck" > /dev/null || fail "train changed the checkpoint already there"
  no_temporaries train
  echo "ok: eval kept $kept episode(s) and resumed to 24; collect and train named the cause and kept what was there"
' _ "$work" "$gambench" "$fixture"
