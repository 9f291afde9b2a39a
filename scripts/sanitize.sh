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
# Mesa's on-disk shader cache off, so that this job compiles every shader itself and does not
# depend on what the Release suite before it left in the cache. (It was first turned off for a
# crash of LeakSanitizer's tracer at exit, "Tracer caught signal 11", which came and went with the
# cache. Its cause was found later: tests/CMakeLists.txt, intercept_tls_get_addr=0.)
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
# No rerun: LeakSanitizer's tracer crash at exit ("Tracer caught signal 11 ... LeakSanitizer has
# encountered a fatal error"), which this script used to run again, came from GCC 12's dynamic-TLS
# heuristic, now off (tests/CMakeLists.txt). A test that fails here fails the job.
echo "sanitize: build $((built - start)) s, quick suite $((SECONDS - built)) s"
exit $rc
