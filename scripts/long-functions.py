#!/usr/bin/env python3
"""Lists the functions in src/ longer than a limit (default 150 lines; issue 15's rule), longest
first: "LINES FILE:LINE NAME". A function is a definition that starts at column 0 and ends at the
next line that is "}" alone at column 0 (clang-format's layout: namespaces are not indented);
member functions defined inside a class body are not seen, and none is that long.

  scripts/long-functions.py [--limit N] [DIR ...]
"""
import argparse
import os
import re
import sys

START = re.compile(r"^(?!namespace\b|struct\b|class\b|enum\b|union\b|#|//|\s)([^;{}]*\()")


def functions(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        match = START.match(lines[i])
        if not match:
            i += 1
            continue
        # The signature runs until a line ending in "{" (a definition) or ";" (a declaration).
        j = i
        while j < len(lines) and not lines[j].rstrip().endswith(("{", ";")):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";"):
            i = j + 1
            continue
        end = j
        while end < len(lines) and lines[end] != "}":
            end += 1
        name = match.group(1).rstrip("(").split()[-1] if match.group(1).split() else "?"
        yield i + 1, end - i + 1, name
        i = end + 1


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--limit", type=int, default=150)
    parser.add_argument("dirs", nargs="*", default=["src"])
    args = parser.parse_args()
    found = []
    for top in args.dirs:
        for root, _, files in os.walk(top):
            for name in files:
                if name.endswith((".cpp", ".h", ".cu")):
                    path = os.path.join(root, name)
                    found += [(n, f"{path}:{line}", fn) for line, n, fn in functions(path)]
    for n, where, fn in sorted(found, reverse=True):
        if n > args.limit:
            print(f"{n} {where} {fn}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
