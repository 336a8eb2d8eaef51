#!/usr/bin/env python3
"""Holds the shells to their size: no source file of daemon/, sim-bridge/ or
tools/swarmctl/ over 500 lines, and no function there over 120 lines (data
tables aside: a block opened by `= {` is a table, not a function).

  tools/check-sizes.py [--root DIR] [--max-file N] [--max-function N] [--json]

Exit 0 when every file and function is within the limits, 1 naming each one
that is not (file, line, length), 2 for a bad argument. The parse is a brace
count over the code with comments, strings and character literals blanked:
a namespace's braces do not count, and a function is a top-level block (not
a class, struct, enum or union) from its first line to its closing brace.
"""
import argparse
import json
import os
import re
import sys

FOLDERS = ("daemon", "sim-bridge", os.path.join("tools", "swarmctl"))
TYPE_HEAD = re.compile(r"^\s*(template\s*<.*>\s*)?(class|struct|enum|union)\b")


def blank(text):
    """The text with comments, strings and char literals replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + (m.group(1) if m else "") + '"', i)
            j = n if end < 0 else end + len(m.group(1) if m else "") + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(first line, length, head) of each top-level function body in a C++ file."""
    with open(path, encoding="utf-8") as f:
        code = blank(f.read())
    lines = code.split("\n")
    found, depth, start, head, is_fn = [], 0, None, "", False
    namespaces = 0  # open namespace braces, which do not count as depth
    pending = ""  # the code since the last top-level statement or block
    for no, line in enumerate(lines, 1):
        for ch in line:
            if ch == "{":
                if depth == 0 and re.search(r"\bnamespace\b[^;{}]*$", pending):
                    namespaces += 1
                    pending = ""
                    continue
                if depth == 0:
                    start, head = no, " ".join(pending.split())
                    is_fn = not TYPE_HEAD.search(head) and not head.rstrip().endswith("=") and "(" in head
                depth += 1
            elif ch == "}":
                if depth == 0:
                    namespaces = max(0, namespaces - 1)
                    pending = ""
                    continue
                depth -= 1
                if depth == 0:
                    if is_fn:
                        found.append((start, no - start + 1, head[-100:]))
                    pending = ""
            elif depth == 0:
                pending += ch
                if ch == ";":
                    pending = ""
        if depth == 0:
            pending += " "
    return found, len(lines) - (1 if code.endswith("\n") else 0)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    p.add_argument("--max-file", type=int, default=500)
    p.add_argument("--max-function", type=int, default=120)
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    if a.max_file < 1 or a.max_function < 1:
        print("check-sizes: --max-file and --max-function want positive numbers", file=sys.stderr)
        return 2
    over = []
    longest = (0, "")
    for folder in FOLDERS:
        base = os.path.join(a.root, folder)
        if not os.path.isdir(base):
            print("check-sizes: %s: no such folder (is --root the source tree?)" % base, file=sys.stderr)
            return 2
        for dirpath, _, names in os.walk(base):
            for name in sorted(names):
                if not name.endswith((".cc", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, a.root)
                fns, length = functions(path)
                if length > a.max_file:
                    over.append({"file": rel, "line": 1, "lines": length, "what": "file"})
                for start, n, head in fns:
                    if n > longest[0]:
                        longest = (n, "%s:%d" % (rel, start))
                    if n > a.max_function:
                        over.append({"file": rel, "line": start, "lines": n, "what": "function " + head})
    if a.json:
        print(json.dumps({"over": over, "longest_function": {"lines": longest[0], "at": longest[1]}}))
    else:
        for o in over:
            limit = a.max_file if o["what"] == "file" else a.max_function
            print("%s:%d: %s is %d lines (limit %d)" % (o["file"], o["line"], o["what"], o["lines"], limit))
        print("check-sizes: %d over the limits; the longest function is %d lines (%s)" % (len(over), longest[0],
                                                                                         longest[1]))
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
