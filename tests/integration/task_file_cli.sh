#!/usr/bin/env bash
# A new task written as a file only, in a temporary folder: two blocks put into one
# basket in order. It runs through check, expert, collect, train (a few steps) and eval
# via the CLI with --task-dir, and broken task files are refused with exit code 2.
set -euo pipefail
gambench="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tasks"
cat > "$work/tasks/two_blocks_basket.toml" <<'TOML'
[task]
name = "two_blocks_basket"
instruction = "put the red block and then the blue block in the basket"
max_steps = 100

[[object]]
name = "red"
shape = "box"
size = [0.03, 0.03, 0.03]
colour = [0.8, 0.1, 0.1]
mass = 0.05
friction = 0.9
yaw_noise = 0.05

[[object]]
name = "blue"
shape = "box"
size = [0.03, 0.03, 0.03]
colour = [0.1, 0.2, 0.8]
mass = 0.05
friction = 0.9

[[object]]
name = "basket"
asset = "objects/yellow_basket.urdf"
movable = false
position = [0.28, -0.12]

[layout]
min_separation = 0.06

[layout.grid.corner_pairs]
objects = ["red", "blue"]
centre = [0.30, 0.10]
half_edges = [0.04]
yaws = [0.0, 0.4]

[goal]
stages = [["in(red, basket)"], ["in(blue, basket)"]]

[expert]
strategies = [{ name = "left", side = 1, lift = 0.10 }, { name = "right", side = -1, lift = 0.10 }]

[[expert.step]]
pick = "red"
grasp_height = 0.003
grasp_symmetry = 1.5707963267948966
[[expert.step]]
place = "red"
in = "basket"
[[expert.step]]
pick = "blue"
grasp_height = 0.003
grasp_symmetry = 1.5707963267948966
[[expert.step]]
place = "blue"
in = "basket"
TOML
g=("$gambench" --task-dir "$work/tasks")

"${g[@]}" check "$work/tasks/two_blocks_basket.toml" > "$work/check.out"
grep -q "two_blocks_basket" "$work/check.out" && grep -q "24 configurations" "$work/check.out" ||
  { echo "check did not print the grid"; cat "$work/check.out"; exit 1; }
"${g[@]}" plugins | grep "two_blocks_basket" | grep -q "$work/tasks/two_blocks_basket.toml" ||
  { echo "plugins does not list the task with its file"; exit 1; }

# Exit 0 only at 95% or more on the grid.
"${g[@]}" expert --task two_blocks_basket --noise-seeds 1 --out "$work/expert.json" > "$work/expert.out" 2>&1 ||
  { echo "the expert does not solve the two-stage task"; cat "$work/expert.out"; exit 1; }

"${g[@]}" collect --task two_blocks_basket --episodes 3 --out "$work/demos.hdf5" > /dev/null 2>&1
"${g[@]}" train --policy regression --data "$work/demos.hdf5" --out "$work/checkpoint" \
  --set train.steps=20 --set train.batch_size=8 > /dev/null 2>&1
"${g[@]}" eval --policy regression --checkpoint "$work/checkpoint" --task two_blocks_basket --out "$work/eval.json" \
  > /dev/null 2>&1
python3 - "$work/eval.json" <<'PY'
import json, sys
episodes = json.load(open(sys.argv[1]))["data"]["episodes"]
assert len(episodes) == 24, len(episodes)
for e in episodes:
    assert e["stages"] == 2 and 0 <= e["stages_completed"] <= 2, e
print("eval: 24 episodes, each with its stages completed")
PY

# Broken files: each refused with its location and exit code 2.
expect_refused() {  # file-body-edit, fragment of the message
  sed "$1" "$work/tasks/two_blocks_basket.toml" > "$work/broken.toml"
  set +e
  "$gambench" check "$work/broken.toml" > "$work/broken.out" 2>&1
  code=$?
  set -e
  [ "$code" = 2 ] || { echo "exit $code (not 2) for: $2"; cat "$work/broken.out"; exit 1; }
  grep -q "broken.toml:[0-9]*:[0-9]*: .*$2" "$work/broken.out" || { echo "no located '$2'"; cat "$work/broken.out"; exit 1; }
}
expect_refused 's/^yaw_noise/yaw_nosie/' "did you mean 'yaw_noise'"
expect_refused 's/^mass = 0.05$/mass = "light"/' "'mass' must be a number"
expect_refused 's|objects/yellow_basket.urdf|objects/no_basket.urdf|' "unknown asset"
expect_refused 's/in(blue, basket)/in(bleu, basket)/' "unknown object 'bleu'"
expect_refused 's/^centre = \[0.30, 0.10\]/centre = [0.60, 0.10]/' "outside its reach"
expect_refused 's/^half_edges = \[0.04\]/half_edges = [0.01]/' "overlap at reset"

# One policy cannot train on tasks that observe different numbers of objects (this
# task's 3, put_spoon's 2): the experiment is refused before any demo is collected.
cat > "$work/mixed.toml" <<'TOML'
[experiment]
name = "mixed"
tasks = ["two_blocks_basket", "put_spoon"]
reference = "regression"
[[variant]]
id = "regression"
label = "Raw regression"
policy = "regression"
TOML
set +e
"${g[@]}" check "$work/mixed.toml" > "$work/mixed.out" 2>&1
code=$?
set -e
[ "$code" = 2 ] && grep -q "mixed.toml: .*different numbers of objects (two_blocks_basket 3, put_spoon 2)" "$work/mixed.out" ||
  { echo "exit $code: mixed object counts not refused"; cat "$work/mixed.out"; exit 1; }
echo "a task written as a file ran through check, expert, collect, train and eval; broken files and mixed object counts exit 2"
