#!/usr/bin/env bash
# keeps.sh CODE REGEX FILES -- command args...
# FILES is a comma-separated list of outputs. Puts a sentinel into each, runs the command through
# expect.sh, and passes only if it passes and every file still holds its sentinel byte for byte,
# with no temporary or backup (".brdfkit-*") left beside it. Give each test's files a folder of
# their own (it is created): another test running at the same time in a shared folder has its own
# temporaries there, and they would be taken for this one's.
set -u
code=$1; regex=$2; files=$3; shift 3
IFS=, read -r -a outs <<<"$files"
for f in "${outs[@]}"; do mkdir -p "$(dirname "$f")" && printf 'sentinel %s\n' "$f" >"$f"; done
"$(dirname "$0")/expect.sh" "$code" "$regex" "$@" || exit 1
for f in "${outs[@]}"; do
  if [ "$(cat "$f")" != "sentinel $f" ]; then echo "FAIL: $f was changed or removed"; exit 1; fi
  left=$(find "$(dirname "$f")" -maxdepth 1 -name ".brdfkit-*")
  if [ -n "$left" ]; then echo "FAIL: temporary left behind: $left"; exit 1; fi
done
echo "ok: ${outs[*]} unchanged"
