#!/usr/bin/env python3
"""scripts/long-functions.py [LINES]: the functions longer than LINES (default 80) lines, from
their signature's first line to their closing brace, in the library, the CLI and the notebooks
(git's files outside tests/, bench/ and fuzz/), longest first: issue 34's "functions at most
about 80 lines". A text scan, not a parser: a definition starts at a line of indentation 0 or 2
with a '(' whose signature (up to 8 lines) ends in '{'; lambdas and nested bodies count within
their function."""
import re
import subprocess
import sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 80
files = subprocess.run(["git", "ls-files", "*.cpp", "*.hpp", "*.h"], capture_output=True,
                       text=True, check=True).stdout.split()
files = [f for f in files if not re.match(r"^(tests|bench|fuzz)/", f)]
skip = re.compile(r"^\s*(namespace|struct|class|enum|template|using|static_assert|typedef|return|"
                  r"if|for|while|switch|else|do|case|public|private|protected)\b")
found = []
for f in files:
    lines = open(f, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if re.match(r"^( {0,2})[A-Za-z_]", line) and not skip.match(line) and "(" in line:
            j, sig = i, line
            while not lines[j].rstrip().endswith(("{", ";")) and j < i + 8 and j + 1 < len(lines):
                j += 1
                sig += lines[j]
            if lines[j].rstrip().endswith("{") and ")" in sig and "=" not in sig.split("(")[0]:
                depth, k = 0, j
                while k < len(lines):
                    depth += lines[k].count("{") - lines[k].count("}")
                    if depth <= 0:
                        break
                    k += 1
                if k - i + 1 > limit:
                    found.append((k - i + 1, f, i + 1, line.strip()[:70]))
                i = k + 1
                continue
        i += 1
found.sort(reverse=True)
print(f"{len(found)} functions over {limit} lines")
for n, f, at, head in found:
    print(f"{n:5d}  {f}:{at}  {head}")
