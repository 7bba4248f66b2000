#!/usr/bin/env python3
"""The longest Rust functions of a source tree, for the closing notes of refactoring issues.

    python3 docs/figures/longest_functions.py [ROOT] [--top N] [--all]

ROOT defaults to the repository (this file's grandparent directory). A function's length is the
number of lines from its `fn` line to its closing brace, inclusive, as `cargo fmt` lays it out.
Without --all, tests are left out: files under `tests/`, `benches/` and `fuzz/`, and `#[cfg(test)]`
modules. To compare with an older commit, extract it first:
`git archive COMMIT | tar -x -C /tmp/old && python3 docs/figures/longest_functions.py /tmp/old`.
"""

import argparse
import os
import re
import sys

FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?"
                r"(?:extern\s+\"[^\"]*\"\s+)?fn\s+([A-Za-z_][A-Za-z0-9_]*)")
IMPL = re.compile(r"^\s*impl\b(?:<[^{]*>)?\s*(?:[^{]*\bfor\s+)?([A-Za-z_][A-Za-z0-9_]*)")


def code_only(line, state):
    """`line` with string, char and comment contents blanked; `state` carries block comments and
    raw/normal strings over lines."""
    out = []
    i = 0
    while i < len(line):
        c = line[i]
        if state["block"]:
            if line.startswith("*/", i):
                state["block"] -= 1
                i += 2
            elif line.startswith("/*", i):
                state["block"] += 1
                i += 2
            else:
                i += 1
            continue
        if state["string"] is not None:
            end = state["string"]
            if end == '"' and c == "\\":
                i += 2
                continue
            if line.startswith(end, i):
                state["string"] = None
                i += len(end)
            else:
                i += 1
            continue
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"] += 1
            i += 2
            continue
        m = re.match(r'r(#*)"', line[i:])
        if m and (i == 0 or not (line[i - 1].isalnum() or line[i - 1] == "_")):
            state["string"] = '"' + m.group(1)
            i += len(m.group(0))
            continue
        if c == '"':
            state["string"] = '"'
            i += 1
            continue
        m = re.match(r"'(\\.[^']*|[^'\\])'", line[i:])
        if m:
            i += len(m.group(0))
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path, skip_tests):
    """(name, first line, length) of every function with a body in the file at `path`."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    state = {"block": 0, "string": None}
    code = [code_only(line, state) for line in lines]
    found = []
    depth = 0
    skip_until = None  # depth at which a #[cfg(test)] module closes
    pending_test = False
    impl_names = []  # (depth at which the impl's body opens, type name)
    for n, line in enumerate(code):
        stripped = lines[n].strip()
        if stripped.startswith("#[cfg(test)]"):
            pending_test = True
        m = FN.match(line)
        if m and skip_until is None:
            start, d, opened = n, 0, False
            for k in range(n, len(code)):
                for ch in code[k]:
                    if ch == "{":
                        d += 1
                        opened = True
                    elif ch == "}":
                        d -= 1
                    elif ch == ";" and not opened and d == 0:
                        break
                else:
                    if opened and d == 0:
                        owner = impl_names[-1][1] + "::" if impl_names else ""
                        found.append((owner + m.group(1), start + 1, k - start + 1))
                        break
                    continue
                break
        im = IMPL.match(line)
        if im and "{" in line:
            impl_names.append((depth + 1, im.group(1)))
        for ch in line:
            if ch == "{":
                depth += 1
                if pending_test and skip_tests and skip_until is None and re.match(r"\s*(pub\s+)?mod\b", line):
                    skip_until = depth - 1
                pending_test = False if re.match(r"\s*(pub\s+)?mod\b", line) else pending_test
            elif ch == "}":
                depth -= 1
                if skip_until is not None and depth == skip_until:
                    skip_until = None
                while impl_names and depth < impl_names[-1][0]:
                    impl_names.pop()
    return found


def main():
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root", nargs="?", default=here)
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--all", action="store_true", help="include tests, benches and fuzz targets")
    args = ap.parse_args()
    rows = []
    for dirpath, dirnames, filenames in os.walk(args.root):
        rel = os.path.relpath(dirpath, args.root)
        parts = rel.split(os.sep)
        if "target" in parts or any(p.startswith(".") and p != "." for p in parts):
            continue
        if not args.all and ({"tests", "benches", "fuzz"} & set(parts)):
            continue
        for name in filenames:
            if name.endswith(".rs"):
                path = os.path.join(dirpath, name)
                for fn, line, length in functions(path, not args.all):
                    rows.append((length, os.path.relpath(path, args.root), line, fn))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    for length, path, line, fn in rows[: args.top]:
        print(f"{length:5d}  {fn}  ({path}:{line})")
    over = sum(1 for r in rows if r[0] > 100)
    print(f"{len(rows)} functions, {over} over 100 lines", file=sys.stderr)


if __name__ == "__main__":
    main()
