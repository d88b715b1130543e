#!/usr/bin/env bash
# Runs clang-tidy (checks in .clang-tidy) over every translation unit of src/ and fuzz/, with
# our headers (include/twip/, src/, fuzz/) reported too and system/third-party headers not.
#
#   tools/clang-tidy.sh [FILE...]      (default: all of src/**/*.cpp and fuzz/*.cpp)
#
# Uses the compilation database of build-tidy/ (configured here with clang++-14, nothing is
# built; TWIP_TIDY_BUILD overrides the directory). Prints only diagnostics; exit status 0 when
# there are none, 1 otherwise. CLANG_TIDY overrides the binary (default clang-tidy-14, else
# clang-tidy). Two files at a time (TIDY_JOBS).
set -euo pipefail
cd "$(dirname "$0")/.."
tidy=${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy)}
build=${TWIP_TIDY_BUILD:-build-tidy}
jobs=${TIDY_JOBS:-2}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTWIP_FUZZ=ON -DTWIP_SANITIZE=address,undefined >/dev/null
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(find src fuzz -name '*.cpp' | sort)
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
if [ ${#files[@]} -eq 0 ]; then
  echo "clang-tidy: no files to check" >&2
  exit 1
fi
# One log and one exit status per file; keep only diagnostics (clang-tidy's "N warnings
# generated" chatter and "Suppressed ..." summaries are dropped). A non-zero status without a
# diagnostic (a crash, an OOM kill) fails too, with the whole log shown.
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} sh -c \
  'log="$4/$(echo "$3" | tr / _)"; "$1" -p "$2" --quiet "$3" >"$log.log" 2>&1; echo $? >"$log.rc"' \
  _ "$tidy" "$build" {} "$out"
status=0
for f in "$out"/*.log; do
  if grep -qE '(warning|error):' "$f"; then
    grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Error while processing' "$f"
    status=1
  elif [ "$(cat "${f%.log}.rc")" != 0 ]; then
    echo "clang-tidy exited with status $(cat "${f%.log}.rc") on ${f##*/}:"
    cat "$f"
    status=1
  fi
done
# The same header diagnostic is printed once per file that includes it; the summary counts
# distinct locations.
if [ $status -ne 0 ]; then
  n=$(cat "$out"/*.log | grep -E '^/.*:[0-9]+:[0-9]+: (warning|error):' | sort -u | wc -l)
  echo "clang-tidy: $n distinct diagnostics" >&2
else
  echo "clang-tidy: no diagnostics in ${#files[@]} files" >&2
fi
exit $status
