#!/usr/bin/env bash
# A plugin's bytes key its cells, so a clone at another path must build the same
# bytes: no plugin may hold the source or build folder's path (an assertion's
# __FILE__, a compiled-in data folder).
set -euo pipefail
plugin_dir="$1"; source_dir="$2"; build_dir="$3"
shopt -s nullglob
plugins=("$plugin_dir"/*.so)
[ "${#plugins[@]}" -gt 0 ] || { echo "FAIL: no plugin in $plugin_dir" >&2; exit 1; }
status=0
for plugin in "${plugins[@]}"; do
  for path in "$source_dir" "$build_dir"; do
    if grep -q -F -a "$path" "$plugin"; then
      echo "FAIL: $plugin holds the path $path:" >&2
      strings -n 8 "$plugin" | grep -F "$path" | head -3 >&2
      status=1
    fi
  done
done
[ "$status" -eq 0 ] && echo "${#plugins[@]} plugins hold neither $source_dir nor $build_dir"
exit "$status"
