#!/usr/bin/env bash
# Installs the build into a scratch prefix and checks that the installed task plugins
# find their assets there: the source tree's assets/ is hidden behind an empty tmpfs in
# a private mount namespace, and GAMBENCH_ASSET_PATH is unset. Exit 77 (skipped) where
# no mount namespace can be made.
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/share/gambench/assets/robots/widowx250/widowx250.urdf" || {
  echo "FAIL: the install has no share/gambench/assets" >&2; exit 1; }
if ! unshare -m true 2>/dev/null; then
  echo "SKIP: cannot make a private mount namespace (unshare -m) to hide the source tree's assets"
  exit 77
fi
unshare -m bash -c '
  set -euo pipefail
  mount -t tmpfs none "$1/assets"
  test -z "$(ls -A "$1/assets")"
  env -u GAMBENCH_ASSET_PATH "$2/prefix/bin/gambench" collect --task put_spoon --episodes 1 --out "$2/demo.hdf5"
' _ "$source_dir" "$work"
echo "the installed put_spoon plugin found its assets under the prefix"
