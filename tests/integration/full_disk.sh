#!/usr/bin/env bash
# An eval whose output file system fills up says why ("No space left on device"), keeps
# the episodes it finished in its journal, and resumes after them once there is room.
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
  mount -t tmpfs -o size=64k none "$work/full"
  # About 8 kB left: room for a few of the 24 episodes.
  head -c 57344 /dev/zero > "$work/full/filler"
  eval_command=("$gambench" eval --policy fixture_policy --checkpoint "$work/ck" --task put_carrot
                --out "$work/full/ev.json" --plugin-dir "$fixture")
  if "${eval_command[@]}" > "$work/first.log" 2>&1; then
    echo "FAIL: eval succeeded on a full file system"; cat "$work/first.log"; exit 1
  fi
  grep -q "No space left on device" "$work/first.log" || { echo "FAIL: no cause named"; cat "$work/first.log"; exit 1; }
  grep -q "episode(s) finished before are kept in it" "$work/first.log" || { echo "FAIL: kept work not named"; cat "$work/first.log"; exit 1; }
  kept=$(grep -c "\"episode\"" "$work/full/ev.json.partial" || true)
  [ "$kept" -gt 0 ] || { echo "FAIL: the journal holds no finished episode"; exit 1; }
  rm "$work/full/filler"
  "${eval_command[@]}" --resume > "$work/second.log" 2>&1 || { echo "FAIL: resume"; cat "$work/second.log"; exit 1; }
  python3 -c "import json,sys; n=len(json.load(open(sys.argv[1]))[\"data\"][\"episodes\"]); sys.exit(0 if n == 24 else 1)" \
    "$work/full/ev.json" || { echo "FAIL: the resumed eval does not hold 24 episodes"; exit 1; }
  echo "ok: cause named, $kept episode(s) kept, resumed to 24"
' _ "$work" "$gambench" "$fixture"
