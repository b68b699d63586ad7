#!/usr/bin/env bash
# Lists the source files over 400 lines and the functions over 60 lines (clang-tidy's
# readability-function-size on the build's compile_commands.json); prints nothing when
# every file and function is within bounds, and exits 1 when one is not.
#   bash scripts/check_sizes.sh [BUILD_DIR]     (default: build, configured by cmake)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
max_file_lines=400
max_function_lines=60
[ -f "$build/compile_commands.json" ] || { echo "check_sizes: no $build/compile_commands.json (run cmake first)" >&2; exit 2; }
found=0
while IFS= read -r f; do
  n=$(wc -l <"$f")
  if [ "$n" -gt "$max_file_lines" ]; then echo "$f: $n lines (over $max_file_lines)"; found=1; fi
done < <(git ls-files '*.cpp' '*.h')
config="{Checks: '-*,readability-function-size', CheckOptions: [{key: readability-function-size.LineThreshold, value: $max_function_lines}]}"
mapfile -t sources < <(git ls-files '*.cpp')
out=$(clang-tidy -quiet -p "$build" --config="$config" --header-filter="^$PWD/(engine|vision|control|network|tests)/" "${sources[@]}" 2>/dev/null | grep -E "warning: function .* exceeds" || true)
if [ -n "$out" ]; then
  sed -E "s#^$PWD/##; s/ \[readability-function-size\]//" <<<"$out" | sort -u
  found=1
fi
exit $found
