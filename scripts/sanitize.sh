#!/usr/bin/env bash
# The sanitizer job: every library, the CLI and the tests built with AddressSanitizer (with
# LeakSanitizer) and UndefinedBehaviorSanitizer in BUILD_DIR, then the whole quick suite run there.
# Any report fails its test: -fno-sanitize-recover ends a run at its first UBSan finding, and
# LeakSanitizer checks every exit with only the Mesa leaks of cmake/lsan.supp suppressed.
# -O2: the Monte Carlo and fitting tests keep their sample counts and run in minutes; -g1: line
# tables, so that every report names file and line, at a third less compile time than -g.
# Benchmarks and notebooks have no tests and are not built.
# Usage: scripts/sanitize.sh [BUILD_DIR [ctest options...]]   (default: build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
[ $# -gt 0 ] && shift
# Mesa's on-disk shader cache off: with shaders already cached (the Release suite that runs first
# compiles the same ones) LeakSanitizer's exit check crashed in its tracer ("Tracer caught signal
# 11 ... LeakSanitizer has encountered a fatal error") after every test of the GL test binaries
# had passed: 7 of 8 runs of BrdfExplorer.RunsInTheExplorerTemplateAndFollowsTheSlider under
# ctest, 0 of 4 with the cache off. The cache only saves compile time; the GL tests run slower
# here without it.
export MESA_SHADER_CACHE_DISABLE=true
# Without the cache llvmpipe compiles every shader of the GL tests, and LLVM's optimisation
# passes are most of that time: GALLIVM_PERF=nopt leaves them out (GlBackends and one GlParity
# test: 37 s -> 22 s here). The shaders compute the same expressions, unoptimised, and the GL
# tests still assert everything they assert in Release; what this job looks for is in brdfkit's
# own code, which keeps its -O2.
export GALLIVM_PERF=nopt
start=$SECONDS
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" \
  -DBRDFKIT_SANITIZE=address,undefined,float-cast-overflow -DBRDFKIT_BUILD_BENCH=OFF -DBRDFKIT_BUILD_NOTEBOOKS=OFF
cmake --build "$build" -j2
built=$SECONDS
rc=0
ctest --test-dir "$build" -L quick -j2 --output-on-failure "$@" || rc=$?
# LeakSanitizer's exit check can still crash in its own tracer, rarely ("Tracer caught signal 11"
# ... "LeakSanitizer has encountered a fatal error": once in 413 tests of a CI-like run, in a
# GL render through the CLI; the check could not run, nothing was found). A test whose output
# is that and no sanitizer report (no AddressSanitizer or LeakSanitizer ERROR, no UBSan runtime
# error) is run again, at most twice; any other failure stands as it is.
tmp="$build/Testing/Temporary"
for attempt in 1 2; do
  [ $rc -ne 0 ] && [ -s "$tmp/LastTestsFailed.log" ] || break
  tracer_only=1
  while IFS=: read -r _ name; do
    out=$(awk -v t="Test: $name" '$0 ~ "^[0-9]+/[0-9]+ " t "$" {p = 1; next}
                                  p && /^<end of output>$/ {exit} p' "$tmp/LastTest.log")
    if ! grep -q "LeakSanitizer has encountered a fatal error" <<<"$out" ||
       ! grep -q "Tracer caught signal" <<<"$out" ||
       grep -Eq "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error" <<<"$out"; then
      tracer_only=0
    fi
  done <"$tmp/LastTestsFailed.log"
  [ $tracer_only -eq 1 ] || break
  echo "sanitize: LeakSanitizer's tracer crashed (no report) in: $(cut -d: -f2 "$tmp/LastTestsFailed.log" | tr '\n' ' ')- run again ($attempt of 2)"
  rc=0
  ctest --test-dir "$build" --rerun-failed --output-on-failure "$@" || rc=$?
done
echo "sanitize: build $((built - start)) s, quick suite $((SECONDS - built)) s"
exit $rc
