#!/usr/bin/env bash
# Installs the SDK from the build tree into a scratch prefix, builds the example policy
# plugin against it with find_package(gambench), and checks the installed host loads it.
set -euo pipefail
build_dir="$1"; example_dir="$2"; build_type="${3:-RelWithDebInfo}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$example_dir" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE="$build_type" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"

output="$("$work/prefix/bin/gambench" plugins --plugin-dir "$work/build")"
echo "$output"
if ! grep -Eq '^policy +nearest_neighbour +out-of-tree example' <<<"$output"; then
  echo "FAIL: the installed host did not load the out-of-tree plugin" >&2
  exit 1
fi
if grep -q "Refused" <<<"$output"; then
  echo "FAIL: something was refused" >&2
  exit 1
fi
echo "out-of-tree plugin loaded by the installed host"
