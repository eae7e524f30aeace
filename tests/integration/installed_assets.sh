#!/usr/bin/env bash
# Installs the build into a scratch prefix and checks that the installed task plugin
# finds its task files and assets there: the source tree's assets/ and plugins/tasks/
# are hidden behind empty tmpfs mounts in a private mount namespace, and
# GAMBENCH_ASSET_PATH and GAMBENCH_TASK_PATH are unset. Exit 77 (skipped) where
# no mount namespace can be made.
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/share/gambench/assets/robots/widowx250/widowx250.urdf" || {
  echo "FAIL: the install has no share/gambench/assets" >&2; exit 1; }
test -f "$work/prefix/share/gambench/tasks/widowx/put_spoon.toml" || {
  echo "FAIL: the install has no share/gambench/tasks" >&2; exit 1; }
if ! unshare -m true 2>/dev/null; then
  echo "SKIP: cannot make a private mount namespace (unshare -m) to hide the source tree's assets"
  exit 77
fi
unshare -m bash -c '
  set -euo pipefail
  mount -t tmpfs none "$1/assets"
  mount -t tmpfs none "$1/plugins/tasks"
  test -z "$(ls -A "$1/assets")"
  env -u GAMBENCH_ASSET_PATH -u GAMBENCH_TASK_PATH "$2/prefix/bin/gambench" plugins | grep put_spoon |
    grep -q "$2/prefix/share/gambench/tasks/widowx/put_spoon.toml"
  env -u GAMBENCH_ASSET_PATH -u GAMBENCH_TASK_PATH "$2/prefix/bin/gambench" collect --task put_spoon --episodes 1 \
    --out "$2/demo.hdf5"
' _ "$source_dir" "$work"
echo "the installed tabletop plugin found put_spoon's task file and assets under the prefix"
