#!/usr/bin/env bash
# Builds the libFuzzer harnesses (bench/fuzz/fuzz_*.cpp) with clang, ASan and UBSan into
# build-fuzz/bin/. Not part of CI. Usage: bash bench/fuzz/build.sh [harness ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${TRAVEL_FUZZ_BUILD:-build-fuzz}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAVEL_FUZZ=ON "${launcher[@]}" >/dev/null
if [ $# -eq 0 ]; then
  targets=$(for f in bench/fuzz/fuzz_*.cpp; do basename "$f" .cpp; done)
else
  targets="$*"
fi
# shellcheck disable=SC2086
cmake --build "$build" -j"${JOBS:-2}" --target travel_fuzz_seeds $targets
echo "built: $(for t in $targets; do printf '%s ' "$build/bin/$t"; done)"
