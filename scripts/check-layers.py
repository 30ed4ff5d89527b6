#!/usr/bin/env python3
"""Holds every include of the tree against the layers the build declares (cmake/Layers.cmake).

A layer is a folder and its CMake library; it may include its own headers and those of the layers it
depends on, directly or through others. The build writes the graph to build/layers.json and runs this
script, so an include that runs up (or sideways) a layer fails the build, as does a cycle in the graph.

  check-layers.py --layers build/layers.json --root .            check; exit 1 on any violation
  check-layers.py --layers build/layers.json --root . --graph    also print the graph, bottom up
  check-layers.py ... --dot                                      the graph for Graphviz instead
  check-layers.py ... --also FILE:INCLUDE                        as if FILE included INCLUDE (the test of
                                                                 this check uses it)
"""
import argparse
import json
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_SUFFIXES = (".h", ".cpp")


def load_layers(path):
    with open(path, encoding="utf-8") as f:
        layers = json.load(f)["layers"]
    by_target = {layer["target"]: layer for layer in layers}
    for layer in layers:
        for dep in layer["depends"]:
            if dep not in by_target:
                sys.exit(f"check-layers: {layer['target']} depends on {dep}, which is not a layer")
    return layers, by_target


def bottom_up(layers, by_target):
    """The layers in an order where each comes after everything it depends on; exits on a cycle."""
    order, state = [], {}

    def visit(target, path):
        if state.get(target) == "done":
            return
        if state.get(target) == "open":
            cycle = path[path.index(target):] + [target]
            sys.exit("check-layers: the layers form a cycle: " + " -> ".join(cycle))
        state[target] = "open"
        for dep in by_target[target]["depends"]:
            visit(dep, path + [target])
        state[target] = "done"
        order.append(target)

    for layer in layers:
        visit(layer["target"], [])
    return order


def reachable(by_target):
    """For each layer: itself and every layer below it."""
    closure = {}

    def below(target):
        if target not in closure:
            seen = {target}
            for dep in by_target[target]["depends"]:
                seen |= below(dep)
            closure[target] = seen
        return closure[target]

    for target in by_target:
        below(target)
    return closure


def owner(path, dirs):
    """The layer whose folder holds `path` (the deepest such folder), or None."""
    best = None
    for d, target in dirs.items():
        if path.startswith(d + "/") and (best is None or len(d) > len(best[0])):
            best = (d, target)
    return best[1] if best else None


def graph_text(order, by_target):
    lines = ["layers, bottom up (each uses only those it names, and theirs):"]
    for target in order:
        layer = by_target[target]
        deps = ", ".join(layer["depends"]) or "(nothing of ours)"
        lines.append(f"  {target:22} {layer['dir'] + '/':22} uses {deps}")
    return "\n".join(lines)


def graph_dot(order, by_target):
    lines = ["digraph layers {", "  rankdir=BT;", "  node [shape=box, fontname=monospace];"]
    for target in order:
        lines.append(f'  "{target}" [label="{by_target[target]["dir"]}/"];')
        for dep in by_target[target]["depends"]:
            lines.append(f'  "{target}" -> "{dep}";')
    lines.append("}")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--layers", required=True, help="build/layers.json, written by CMake")
    parser.add_argument("--root", required=True, help="the source tree")
    parser.add_argument("--graph", action="store_true", help="print the layer graph, bottom up")
    parser.add_argument("--dot", action="store_true", help="print the layer graph for Graphviz")
    parser.add_argument("--also", action="append", default=[], metavar="FILE:INCLUDE",
                        help="check as if FILE also included INCLUDE")
    args = parser.parse_args()

    layers, by_target = load_layers(args.layers)
    order = bottom_up(layers, by_target)
    below = reachable(by_target)
    dirs = {layer["dir"].rstrip("/"): layer["target"] for layer in layers}
    if args.dot:
        print(graph_dot(order, by_target))
        return 0
    if args.graph:
        print(graph_text(order, by_target))

    includes = []  # (file, line, included path)
    for d in dirs:
        top = os.path.join(args.root, d)
        if not os.path.isdir(top):
            sys.exit(f"check-layers: the layer folder {d}/ does not exist")
        for folder, _, names in os.walk(top):
            for name in sorted(names):
                if not name.endswith(SOURCE_SUFFIXES):
                    continue
                path = os.path.relpath(os.path.join(folder, name), args.root).replace(os.sep, "/")
                with open(os.path.join(folder, name), encoding="utf-8") as f:
                    text = f.read()
                for m in INCLUDE.finditer(text):
                    includes.append((path, text.count("\n", 0, m.start()) + 1, m.group(1)))
    for extra in args.also:
        path, _, included = extra.partition(":")
        includes.append((path, 0, included))

    violations = []
    for path, line, included in includes:
        if not os.path.isfile(os.path.join(args.root, included)):
            continue  # not ours: a system or third-party header
        mine, theirs = owner(path, dirs), owner(included, dirs)
        if mine is None:
            continue  # tests, fuzzers and bench programs sit above every layer
        where = f"{path}:{line}" if line else f"{path} (--also)"
        if theirs is None:
            violations.append(f"{where}: includes {included}, which is in no layer")
        elif theirs not in below[mine]:
            violations.append(f"{where}: includes {included}, of {theirs}, which {mine} does not depend on "
                              f"(it may use {', '.join(sorted(below[mine] - {mine})) or 'no other layer'})")
    for v in violations:
        print(v, file=sys.stderr)
    if violations:
        print(f"check-layers: {len(violations)} include(s) run up or across a layer; move the code to the "
              "layer that owns it, or declare the dependency in its CMakeLists if it belongs there",
              file=sys.stderr)
        return 1
    print(f"check-layers: {len(includes)} includes of {len(dirs)} layers, none up a layer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
