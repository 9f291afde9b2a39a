#!/usr/bin/env bash
# nan_options.sh BRDFKIT: every floating-point option of every command (those `brdfkit help CMD`
# lists as FLOAT) refuses nan and inf with exit 2 and a message naming the option. The
# options are found from the help, so an option added later is tested too.
set -u
bk=$1; n=0
for cmd in $("$bk" help | awk '/^Subcommands:/ {s = 1; next} s && NF {print $1}'); do
  for opt in $("$bk" help "$cmd" | sed -nE 's/^ +(-[a-zA-Z0-9],)?(--[a-z0-9-]+) FLOAT.*/\2/p' | sort -u); do
    for v in nan inf -inf; do
      out=$("$bk" "$cmd" "$opt" "$v" 2>&1); rc=$?
      if [ $rc -ne 2 ] || ! grep -Eq -- "$opt: " <<<"$out"; then
        echo "FAIL: brdfkit $cmd $opt $v: exit $rc: $out"; exit 1
      fi
    done
    n=$((n + 1))
  done
done
[ $n -ge 10 ] || { echo "FAIL: found only $n FLOAT options in the help"; exit 1; }
echo "ok: $n floating-point options refuse nan, inf and -inf"
