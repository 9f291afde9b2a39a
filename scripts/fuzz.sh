#!/usr/bin/env bash
# scripts/fuzz.sh [seconds]: builds the libFuzzer targets (fuzz/) with Clang, ASan and UBSan in
# build-fuzz/ and runs each for `seconds` (default: BRDFKIT_FUZZ_SECONDS, 30), two at a time.
# Exit 0 when no target found anything; a finding fails its test, and the input that caused it
# is in build-fuzz/fuzz/artifacts/<reader>/ (replay it with build-fuzz/fuzz/fuzz_<reader> FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-}
args=(-DBRDFKIT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo)
if [[ -n $seconds ]]; then
  [[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "usage: scripts/fuzz.sh [seconds]" >&2; exit 2; }
  args+=("-DBRDFKIT_FUZZ_SECONDS=$seconds")
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz "${args[@]}"
cmake --build build-fuzz --target fuzz_all -j2
ctest --test-dir build-fuzz -L fuzz -j2 --output-on-failure
