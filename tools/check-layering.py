#!/usr/bin/env python3
"""Checks the project's layering: the components CMake declared (cmake/swarmproof.cmake
writes them to components.json) against the includes in their folders.

Within a component, a part's private header (one named STEM_internal.h)
may be included only by that part's own files: those in the same folder
whose names begin with STEM (sim-bridge/bridge_internal.h by bridge.cc,
bridge_lockstep.cc, ...), never by another part.

Usage: check-layering.py COMPONENTS_JSON SOURCE_ROOT
Prints one line per violation and exits 1 if there is any, 0 otherwise.
"""
import json
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]', re.M)
SOURCE_EXTENSIONS = (".h", ".cc", ".c")
# What each top-level folder may depend on, besides itself.
ALLOWED = {
    "lib": {"lib"},
    "platform": {"lib", "platform"},
    "daemon": {"lib", "platform", "daemon"},
    "sim-bridge": {"lib", "platform", "sim-bridge"},
    "tools": {"lib", "platform", "tools"},
    "tests": {"lib", "platform", "daemon", "sim-bridge", "tools", "tests"},
}
# The core has no I/O, no clock and no DDS: system headers it may not include.
LIB_FORBIDDEN_SYSTEM = re.compile(
    r"^(dds/|spdlog/|CLI/|sys/socket\.h|netinet/|arpa/|fstream$|iostream$|filesystem$|chrono$|ctime$|time\.h$|"
    r"unistd\.h$|fcntl\.h$|random$)")
# Exceptions to the rule above, each with its reason.
LIB_SYSTEM_EXCEPTIONS = {
    ("lib/util/page_allocator.cc", "sys/mman.h"): "memory mapping, not I/O",
}


def top(folder):
    return folder.split("/", 1)[0]


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        components = {c["name"]: c for c in json.load(f)}
    root = argv[2]
    problems = []

    for c in components.values():
        if top(c["folder"]) not in ALLOWED:
            problems.append("%s: folder %s is not under a known top-level folder" % (c["name"], c["folder"]))
        for d in c["deps"]:
            if d not in components:
                problems.append("%s depends on %s, which is not a component" % (c["name"], d))

    # Cycles among the declared dependencies.
    state = {}

    def visit(name, path):
        if state.get(name) == "done":
            return
        if state.get(name) == "active":
            cycle = path[path.index(name):] + [name]
            problems.append("dependency cycle: " + " -> ".join(cycle))
            return
        state[name] = "active"
        for d in components[name]["deps"]:
            if d in components:
                visit(d, path + [name])
        state[name] = "done"

    for name in sorted(components):
        visit(name, [])

    closure = {}

    def reach(name):
        if name not in closure:
            closure[name] = set()
            out = {name}
            for d in components[name]["deps"]:
                if d in components:
                    out |= reach(d)
            closure[name] = out
        return closure[name]

    for c in components.values():
        for d in c["deps"]:
            if d not in components:
                continue
            dep = components[d]
            if top(dep["folder"]) not in ALLOWED.get(top(c["folder"]), set()):
                problems.append("%s (%s/) may not depend on %s (%s/): %s/ may use only %s" % (
                    c["name"], c["folder"], d, dep["folder"], top(c["folder"]),
                    ", ".join(sorted(ALLOWED[top(c["folder"])]))))
            if dep["testonly"] and not c["testonly"] and top(c["folder"]) != "tests":
                problems.append("%s is production code but depends on the test-only %s" % (c["name"], d))

    # Which components own a file: the one listing it among its sources, else
    # those whose folder is the longest prefix of its path.
    by_source = {}
    for c in components.values():
        for src in c.get("srcs", []):
            by_source[src] = {c["name"]}

    def owners(path):
        if path in by_source:
            return by_source[path]
        best, names = -1, set()
        for c in components.values():
            folder = c["folder"]
            if path.startswith(folder + "/") and len(folder) >= best:
                if len(folder) > best:
                    best, names = len(folder), set()
                names.add(c["name"])
        return names

    def resolve(including, inc):
        for candidate in (inc, "lib/" + inc, os.path.join(os.path.dirname(including), inc),
                          os.path.join(top(including), inc)):
            candidate = os.path.normpath(candidate)
            if os.path.isfile(os.path.join(root, candidate)):
                return candidate
        return None

    checked = set()
    for c in components.values():
        for dirpath, _, files in os.walk(os.path.join(root, c["folder"])):
            for fn in sorted(files):
                if not fn.endswith(SOURCE_EXTENSIONS):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, fn), root)
                mine = owners(rel)
                if rel in checked or c["name"] not in mine:
                    continue
                checked.add(rel)
                allowed = set()
                for name in mine:
                    allowed |= reach(name)
                with open(os.path.join(root, rel), errors="replace") as f:
                    text = f.read()
                for kind, inc in INCLUDE.findall(text):
                    if kind == "<":
                        if top(c["folder"]) == "lib" and LIB_FORBIDDEN_SYSTEM.match(inc) and \
                                (rel, inc) not in LIB_SYSTEM_EXCEPTIONS:
                            problems.append("%s includes <%s>: lib/ has no I/O, no clock and no DDS" % (rel, inc))
                        continue
                    target = resolve(rel, inc)
                    if target is None:
                        problems.append('%s includes "%s", which is not a file of this project' % (rel, inc))
                        continue
                    base = os.path.basename(target)
                    if base.endswith("_internal.h"):
                        stem = base[:-len("_internal.h")]
                        if os.path.dirname(target) != os.path.dirname(rel) or \
                                not os.path.basename(rel).startswith(stem):
                            problems.append('%s includes "%s", the private header of part %s: only %s/%s*.cc and '
                                            '.h may' % (rel, inc, stem, os.path.dirname(target), stem))
                    theirs = owners(target)
                    if not theirs:
                        problems.append('%s includes "%s", which no component owns' % (rel, inc))
                    elif not theirs & allowed:
                        dep = sorted(theirs)[0]
                        problems.append('%s includes "%s" (component %s), but %s does not depend on %s' % (
                            rel, inc, dep, "/".join(sorted(mine)), dep))

    for p in problems:
        print("check-layering: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
