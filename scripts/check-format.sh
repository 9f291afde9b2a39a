#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from what .clang-format makes of it; lists the
# files. Run `git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format-14 -i` to fix.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format-14 --dry-run -Werror
