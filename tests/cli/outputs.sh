#!/usr/bin/env bash
# outputs.sh CASE BRDFKIT WORKDIR MATERIALS_DIR
# The output cases of the second hostile-input round (issue 31), each through the real binary,
# in a fresh folder of its own (WORKDIR/CASE): a failed run changes no existing output, an output
# never replaces an input or anything that is not a regular file, and leaves nothing behind.
set -u
case=$1; bk=$2; dir=$3/$1; m=$4
rm -rf "$dir"; mkdir -p "$dir"; cd "$dir" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
leftovers() {  # temporaries, backups, gnuplot scripts
  local left
  left=$(find . "${TMPDIR:-/tmp}" -maxdepth 1 \( -name '.brdfkit-*' -o -name 'brdfkit-plot-*' \) 2>/dev/null)
  [ -z "$left" ] || fail "left behind: $left"
}
expect() {  # expect CODE REGEX command...: runs it, checks the exit code and the message
  local code=$1 regex=$2; shift 2
  out=$("$@" 2>&1); rc=$?
  [ "$rc" -eq "$code" ] || fail "exit $rc, expected $code: $* -> $out"
  grep -Eq -- "$regex" <<<"$out" || fail "output does not match /$regex/: $out"
}
export TMPDIR=$dir/tmp; mkdir -p "$TMPDIR"
case $case in
  fsize)  # RLIMIT_FSIZE: EFBIG named, no SIGXFSZ death, no temporary, no output
    expect 2 "cannot write f.binary: File too large" sh -c "ulimit -f 1000; exec \"\$0\" measure \"\$1\" --grid merl -o f.binary" "$bk" "$m/gold_beckmann_smith.json"
    [ ! -e f.binary ] || fail "f.binary was written"
    leftovers ;;
  fifo)  # a FIFO is written through, never replaced by a regular file
    mkfifo out.frag
    timeout 20 cat out.frag >got.txt &  # bounded: with the FIFO replaced, nothing ever opens it
    reader=$!
    expect 0 "" "$bk" glsl "$m/gold_beckmann_smith.json" -o out.frag
    wait $reader
    [ -p out.frag ] || fail "out.frag is no longer a FIFO"
    grep -q "bk_gold" got.txt || fail "the shader did not go through the FIFO"
    leftovers ;;
  device)  # a character device (a copy of /dev/null where we may make one) is written through
    if mknod devnull c 1 3 2>/dev/null; then dev=devnull; else dev=/dev/null; fi
    expect 0 "" "$bk" glsl "$m/gold_beckmann_smith.json" -o "$dev"
    [ -c "$dev" ] || fail "$dev is no longer a character device"
    leftovers ;;
  directory)  # a directory as output: refused by name, nothing replaced
    mkdir isdir.frag isdir.png
    printf 'keep\n' >keep.vert; printf 'keep\n' >keep.exr
    expect 2 "cannot write isdir.frag: it is a directory" "$bk" glsl --scene sphere_point --vertex keep.vert -o isdir.frag
    [ "$(cat keep.vert)" = keep ] || fail "keep.vert was replaced"
    expect 2 "cannot write isdir.png: it is a directory" "$bk" render sphere_point --width 32 --height 24 -o keep.exr --png isdir.png
    [ "$(cat keep.exr)" = keep ] || fail "keep.exr was replaced"
    leftovers ;;
  input)  # an output that is an input of the run (the template included) is refused
    "$bk" measure "$m/red_plastic.json" --grid astm-like -o d.astm >/dev/null 2>&1 || fail "measure"
    cp d.astm d.orig; cp "$m/red_plastic.json" t.json; cp t.json t.orig
    expect 2 "cannot write d.astm: it is an input of this run" "$bk" fit d.astm --model lambert -o d.astm
    cmp -s d.astm d.orig || fail "d.astm was replaced"
    expect 2 "cannot write t.json: it is an input of this run" "$bk" fit d.astm --model t.json -o t.json
    cmp -s t.json t.orig || fail "the template was replaced"
    expect 2 "cannot write t.json: it is an input of this run" "$bk" glsl t.json -o t.json
    cmp -s t.json t.orig || fail "t.json was replaced by GLSL"
    ln t.json hard.json
    expect 2 "cannot write hard.json: it is the same file as the input t.json" "$bk" glsl t.json -o hard.json
    cmp -s t.json t.orig || fail "t.json was replaced through its hard link"
    leftovers ;;
  same)  # two outputs of one run on one file: refused, nothing written
    "$bk" measure "$m/red_plastic.json" --grid astm-like -o d.astm >/dev/null 2>&1 || fail "measure"
    expect 2 "cannot write same.glsl: two outputs of this run are the same file" "$bk" glsl --scene sphere_point -o same.glsl --vertex same.glsl
    [ ! -e same.glsl ] || fail "same.glsl was written"
    expect 2 "cannot write .*r.exr: the output r.exr and it are the same file|cannot write r.exr: two outputs" "$bk" fit d.astm --model lambert -o r.exr --image r
    [ ! -e r.exr ] || fail "r.exr was written"
    expect 2 "cannot write t.exr: two outputs of this run are the same file" "$bk" render sphere_point --width 32 --height 24 -o t.exr --reference t.exr
    [ ! -e t.exr ] || fail "t.exr was written"
    mkdir sub
    expect 2 "the output sub/../u.frag and it are the same file" "$bk" glsl --scene sphere_point -o u.frag --vertex sub/../u.frag
    leftovers ;;
  long_name)  # a legal 244-byte name has a temporary (a short random name)
    name=$(printf 'a%.0s' $(seq 239)).frag
    expect 0 "" "$bk" glsl "$m/gold_beckmann_smith.json" -o "$name"
    grep -q bk_gold "$name" || fail "the 244-byte output was not written"
    leftovers ;;
  sigterm)  # SIGTERM while fit draws its figures: gnuplot ended, every file removed
    command -v gnuplot >/dev/null || { echo "no gnuplot: nothing to end"; exit 0; }
    "$bk" measure "$m/red_plastic.json" --grid astm-like -o d.astm >/dev/null 2>&1 || fail "measure"
    # a gnuplot that waits 30 s before it draws: the signal comes while it runs, every time
    mkdir bin
    printf '#!/bin/sh\nsleep 30\nexec %s "$@"\n' "$(command -v gnuplot)" >bin/gnuplot
    chmod +x bin/gnuplot
    PATH=$dir/bin:$PATH "$bk" fit d.astm --model cook-torrance --starts 1 -o f.json >fit.log 2>&1 &
    pid=$!
    for _ in $(seq 3000); do  # until a gnuplot script exists (up to 300 s: a sanitizer build)
      [ -n "$(find "$TMPDIR" -maxdepth 1 -name 'brdfkit-plot-*')" ] && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.1
    done
    if [ -z "$(find "$TMPDIR" -maxdepth 1 -name 'brdfkit-plot-*')" ]; then
      if kill -0 $pid 2>/dev/null; then
        kill -KILL $pid; fail "fit drew no figure within 300 s (nothing tested)"
      fi
      fail "fit ended before it drew (nothing tested): $(cat fit.log)"
    fi
    kill -TERM $pid; wait $pid; rc=$?
    [ $rc -eq 143 ] || fail "fit exited $rc, expected 143 (SIGTERM)"
    sleep 1  # a gnuplot left running would write its PNG temporary again by now
    if grep -qsF "$dir/bin/gnuplot" /proc/[0-9]*/cmdline; then fail "gnuplot outlived brdfkit"; fi
    leftovers
    [ ! -e f.json ] || fail "f.json was written"
    [ -z "$(find . -name '*.png')" ] || fail "a figure was written: $(find . -name '*.png')" ;;
  *) fail "unknown case $case" ;;
esac
echo "ok: $case"
