#!/usr/bin/env python3
"""The functions longer than a limit (default 80 lines, from the line of their opening brace to
the line of their closing one), in the given folders' C and C++ files.

    scripts/long_functions.py include src apps python/src matlab   # production code
    scripts/long_functions.py --max 60 tests

A brace scan, not a parser: comments, strings and preprocessor lines are blanked first, and a
brace opens a function where the text before it holds a ')' and is no class, struct, union,
enum or namespace. Prints LINES FILE:LINE SIGNATURE-TAIL, longest first; exits 1 when any is
found. (clang-tidy's readability-function-size would be the parser's answer, but clang 14
crashes on toml++'s headers.)
"""
import argparse
import os
import re
import sys

SCOPE = re.compile(r"^(template\s*<.*>\s*)?(namespace|struct|class|union|enum)\b")
EXTERN = re.compile(r"\b(namespace|extern \"\")\s*\w*\s*$")


def blank(src):
    """src with preprocessor lines, comments and string and character literals blanked; the
    line breaks are kept, so line numbers stay."""
    src = "\n".join("" if l.lstrip().startswith("#") else l for l in src.split("\n"))
    out, i, n = [], 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            i = n if j < 0 else j
            continue
        if src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * src.count("\n", i, j))
            i = j
            continue
        raw = re.match(r'R"([^(]*)\(', src[i:]) if src.startswith('R"', i) else None
        if raw:
            end = ")" + raw.group(1) + '"'
            j = src.find(end, i)
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * src.count("\n", i, j))
            i = j
            continue
        if c == '"' or (c == "'" and not (i > 0 and src[i - 1].isalnum())):  # not 1'000
            j = i + 1
            while j < n and src[j] != c:
                j += 2 if src[j] == "\\" else 1
            out.append('""')
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def opens_function(before):
    """Whether a brace after the text `before` (since the last ; { or }) opens a function
    body: a ')' in it, no class-like or namespace scope, no initialiser (= {...}, return {...})."""
    if SCOPE.match(before) or EXTERN.search(before) or before.endswith('extern ""'):
        return False
    if ")" not in before or re.search(r"=\s*$", before):
        return False
    return not re.search(r"(=|return)\s*[\w:<>]*\s*$", before.split(")")[-1])


def functions(path):
    """(lines, first line, signature tail) of every outermost function body of a file."""
    text = blank(open(path, errors="replace").read())
    found, stack, start, line, depth = [], [], 0, 1, 0
    for i, ch in enumerate(text):
        if ch == "\n":
            line += 1
        elif ch == ";":
            start = i + 1
        elif ch == "{":
            before = " ".join(text[start:i].split())
            is_fn = depth == 0 and opens_function(before)
            depth += is_fn
            stack.append((is_fn, line, before[-80:]))
            start = i + 1
        elif ch == "}":
            if stack:
                is_fn, first, sig = stack.pop()
                if is_fn:
                    depth -= 1
                    found.append((line - first + 1, first, sig))
            start = i + 1
    return found


def scan(roots, limit):
    """The functions over `limit` lines below the folders, longest first."""
    long = []
    for root in roots:
        for folder, _, files in os.walk(root):
            for name in files:
                if name.endswith((".cpp", ".hpp", ".c", ".h")):
                    path = os.path.join(folder, name)
                    long += [(n, path, first, sig) for n, first, sig in functions(path) if n > limit]
    return sorted(long, reverse=True)


def main():
    ap = argparse.ArgumentParser(description="functions longer than --max lines")
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("folders", nargs="+")
    args = ap.parse_args()
    found = scan(args.folders, args.max)
    for lines, path, line, sig in found:
        print(f"{lines} {path}:{line} {sig}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
