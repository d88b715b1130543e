#!/usr/bin/env bash
# Builds one libFuzzer target (clang-14, -fsanitize=fuzzer,address,undefined, in build-fuzz/)
# and runs it for SECONDS.
#
#   tools/fuzz.sh TARGET SECONDS [libFuzzer flags...]
#
# TARGET: robot_params | experiment_file | gain_file | trajectory | identification_log
# (a fuzz_ prefix is accepted).
# The working corpus is build-fuzz/corpus/fuzz_TARGET, seeded from models/*.yaml,
# experiments/*.yaml (robot: rewritten to paper.yaml, which the target provides),
# fuzz/seeds/fuzz_TARGET/ and tests/fuzz_regressions/fuzz_TARGET/. Crash, leak, timeout and
# out-of-memory inputs go to build-fuzz/artifacts/fuzz_TARGET/; a new one belongs in
# tests/fuzz_regressions/fuzz_TARGET/ (tests/test_fuzz_regressions.cpp replays it) once fixed.
# Exit status is libFuzzer's: 0 when nothing was found. TWIP_FUZZ_BUILD overrides the build dir.
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] || usage
target=fuzz_${1#fuzz_}
seconds=$2
shift 2
case "$target" in
  fuzz_robot_params | fuzz_experiment_file) dict=fuzz/yaml.dict ;;
  fuzz_gain_file) dict=fuzz/json.dict ;;
  fuzz_trajectory | fuzz_identification_log) dict=fuzz/csv.dict ;;
  *) echo "tools/fuzz.sh: unknown target $target" >&2; usage ;;
esac
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "tools/fuzz.sh: SECONDS must be a whole number" >&2; usage; }

# clang-14 and its compiler-rt (libclang_rt.fuzzer) are Debian packages; not needed by CI.
packages=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "tools/fuzz.sh: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${TWIP_FUZZ_BUILD:-build-fuzz}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTWIP_FUZZ=ON -DTWIP_SANITIZE=address,undefined -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" -j 2 --target "$target"

corpus=$build/corpus/$target
artifacts=$build/artifacts/$target/
mkdir -p "$corpus" "$artifacts"
seed() { [ -f "$1" ] && cp -n "$1" "$corpus/seed_$(basename "$1")" || true; }
case "$target" in
  fuzz_robot_params) for f in models/*.yaml; do seed "$f"; done ;;
  fuzz_experiment_file)
    for f in experiments/*.yaml; do
      out="$corpus/seed_$(basename "$f")"
      [ -e "$out" ] || sed 's|^robot:.*|robot: paper.yaml|' "$f" >"$out"
    done ;;
esac
for f in fuzz/seeds/"$target"/* tests/fuzz_regressions/"$target"/*; do seed "$f"; done

export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
exec "$build/$target" -max_total_time="$seconds" -dict="$dict" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -artifact_prefix="$artifacts" -print_final_stats=1 "$@" "$corpus"
