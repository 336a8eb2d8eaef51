#!/usr/bin/env python3
"""Draws the component graph that CMake declared (build/components.json, written
by cmake/swarmproof.cmake at configuration) as a Mermaid flowchart, and keeps
docs/architecture.md's copy of it current.

Usage:
  architecture-graph.py COMPONENTS_JSON                 print the diagram
  architecture-graph.py COMPONENTS_JSON --dot           print it as Graphviz DOT
  architecture-graph.py COMPONENTS_JSON --update DOC    rewrite DOC's diagram in place
  architecture-graph.py COMPONENTS_JSON --check DOC     exit 1 if DOC's diagram is stale

The diagram shows each component once, grouped by top-level folder, and the
transitive reduction of the declared dependencies: an arrow a -> b is drawn
only when a does not already reach b through another dependency.
"""
import json
import sys

BEGIN = "<!-- components:begin (tools/architecture-graph.py writes this block) -->"
END = "<!-- components:end -->"
GROUPS = [("lib", "lib/: the pure core"), ("platform", "platform/: OS and DDS"), ("daemon", "daemon/"),
          ("sim-bridge", "sim-bridge/"), ("tools", "tools/"), ("tests", "tests/: test-only")]


def load(path):
    with open(path) as f:
        return {c["name"]: c for c in json.load(f)}


def reduced_edges(components):
    reach = {}

    def closure(name):
        if name not in reach:
            reach[name] = set()
            out = set()
            for d in components[name]["deps"]:
                out |= {d} | closure(d)
            reach[name] = out
        return reach[name]

    edges = []
    for name in sorted(components):
        deps = components[name]["deps"]
        for d in sorted(set(deps)):
            implied = any(d in closure(other) for other in deps if other != d)
            if not implied:
                edges.append((name, d))
    return edges


def node_id(name):
    return "c_" + name.replace("-", "_")


def mermaid(components):
    lines = ["```mermaid", "flowchart TB"]
    for folder, title in GROUPS:
        members = sorted(n for n, c in components.items() if c["folder"].split("/")[0] == folder)
        if not members:
            continue
        lines.append('  subgraph %s["%s"]' % (folder.replace("-", "_"), title))
        for n in members:
            label = n if components[n]["kind"] != "EXECUTABLE" else n + " (program)"
            lines.append('    %s["%s"]' % (node_id(n), label))
        lines.append("  end")
    for a, b in reduced_edges(components):
        lines.append("  %s --> %s" % (node_id(a), node_id(b)))
    lines.append("```")
    return "\n".join(lines) + "\n"


def dot(components):
    lines = ["digraph swarmproof {", "  rankdir=TB; node [shape=box, fontname=Helvetica];"]
    for folder, title in GROUPS:
        members = sorted(n for n, c in components.items() if c["folder"].split("/")[0] == folder)
        if not members:
            continue
        lines.append('  subgraph "cluster_%s" { label="%s";' % (folder, title))
        for n in members:
            lines.append('    "%s";' % n)
        lines.append("  }")
    for a, b in reduced_edges(components):
        lines.append('  "%s" -> "%s";' % (a, b))
    lines.append("}")
    return "\n".join(lines) + "\n"


def splice(doc_text, diagram):
    if BEGIN not in doc_text or END not in doc_text:
        raise SystemExit("architecture-graph: the document has no %s ... %s block" % (BEGIN, END))
    head, rest = doc_text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + BEGIN + "\n" + diagram + END + tail


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    components = load(argv[1])
    if len(argv) == 2:
        sys.stdout.write(mermaid(components))
        return 0
    if argv[2] == "--dot" and len(argv) == 3:
        sys.stdout.write(dot(components))
        return 0
    if argv[2] in ("--update", "--check") and len(argv) == 4:
        with open(argv[3]) as f:
            text = f.read()
        new = splice(text, mermaid(components))
        if argv[2] == "--check":
            if new != text:
                print("architecture-graph: %s is stale: run tools/architecture-graph.py %s --update %s" % (
                    argv[3], argv[1], argv[3]), file=sys.stderr)
                return 1
            return 0
        if new != text:
            with open(argv[3], "w") as f:
                f.write(new)
        return 0
    print(__doc__.strip(), file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
