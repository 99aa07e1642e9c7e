#!/usr/bin/python3
"""Fails when an include points up a layer or across core's declared module graph.

Layers (architecture.md: app -> widgets -> core): core/** includes no Qt header and nothing of
widgets/ or app/; widgets/** and its tests (tests/widgets/**) include nothing of app/; core's
tests (tests/core/**, tests/support/**) stay in core's layer as core does. Inside core, module A
(core/A/...) may include module B's headers only if CORE_MODULES below declares A -> B, and the
declared graph has no cycle other than the KNOWN_CYCLES still to be removed. A new dependency is
thus one line here, where a cycle it closes is refused.

Usage: check_layers.py SOURCE_DIR [--graph]   (--graph prints the modules' includes and exits)
"""
import os
import re
import sys

# Who may include whom inside core: module -> the modules its files include. Keep it the
# includes that exist (the check notes declared edges no file uses).
CORE_MODULES = {
    "error": [],
    "memory": ["error"],  # memory_bound: what a file may ask for, against the machine's memory
    "task": ["error"],
    "distributed": ["error"],  # the processes that train together (communicator.h; MPI in tof_mpi)
    "serial": ["error", "memory"],
    "camera": ["error", "serial"],
    "labels": ["error", "serial"],
    "io": ["camera", "error", "labels", "memory", "serial"],
    "imaging": ["error", "labels"],
    "geometry": ["camera", "error", "memory", "task"],
    "preprocess": ["camera", "error", "geometry"],
    "registration": ["camera", "error", "imaging"],
    "exporters": ["error", "serial"],
    "evaluation": ["error", "labels", "serial"],
    "calib": ["camera", "error", "geometry", "imaging", "io", "serial", "task"],
    "importers": ["camera", "error", "io", "labels", "memory", "serial", "task"],
    "synth": ["camera", "error", "geometry", "io", "labels", "project", "serial", "task"],
    "project": ["error", "io", "labels", "serial", "task"],
    "features": ["camera", "error", "geometry", "imaging", "io", "labels", "memory", "preprocess", "project", "task"],
    "forest": ["distributed", "error", "evaluation", "features", "io", "labels", "memory", "serial", "task"],
    "objects": ["camera", "error", "forest", "geometry", "importers", "io", "registration", "serial", "synth", "task"],
    "edit": ["error", "labels", "project"],
    # session: the open project the workbench and tofcli share (recordings, labels, class edits,
    # the model history): above project and forest, as features (under forest) reads projects.
    "session": ["error", "forest", "project", "task"],
    "experiments": ["error", "evaluation", "features", "forest", "importers", "serial", "synth", "task"],
}

# Cycles that exist today, each with what removes it. Nothing else may close a cycle.
# (synth <-> project went when the seed class preset moved to labels/seed_classes.h: synth
# makes the demo project, project knows nothing of synth.)
KNOWN_CYCLES = []

QT_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](Qt[A-Za-z]*/|Q[A-Z][A-Za-z0-9]*(\.h)?[>"])')
PROJECT_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](core|widgets|app)/([^/">]+)/?[^">]*[">]')
SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".cxx", ".inl")


def sources(root, folder):
    for dirpath, _, files in os.walk(os.path.join(root, folder)):
        for name in sorted(files):
            if name.endswith(SOURCE_SUFFIXES):
                path = os.path.join(dirpath, name)
                yield os.path.relpath(path, root), path


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            if "#" in line and "include" in line:
                yield number, line.rstrip("\n")


def cycles(graph):
    """Strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(component)

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = argv[1]
    problems = []
    used = {}  # (from module, to module) -> first "file:line" that includes it
    for rel, path in sources(root, "core"):
        module = rel.split(os.sep)[1] if rel.count(os.sep) >= 2 else None
        for number, line in includes(path):
            where = f"{rel}:{number}"
            if QT_INCLUDE.match(line):
                problems.append(f"{where}: core includes a Qt header ({line.strip()}); core has no Qt")
                continue
            m = PROJECT_INCLUDE.match(line)
            if not m:
                continue
            layer, target = m.group(1), m.group(2)
            if layer != "core":
                problems.append(f"{where}: core includes {layer}/ ({line.strip()}); only {layer} may include core")
            elif module and target != module:
                used.setdefault((module, target), where)
    for folder in ("tests/core", "tests/support"):
        for rel, path in sources(root, folder):
            for number, line in includes(path):
                m = PROJECT_INCLUDE.match(line)
                if QT_INCLUDE.match(line) or (m and m.group(1) != "core"):
                    problems.append(f"{rel}:{number}: a core test includes {line.strip()}; core's tests link only core")
    for folder in ("widgets", "tests/widgets"):
        for rel, path in sources(root, folder):
            for number, line in includes(path):
                m = PROJECT_INCLUDE.match(line)
                if m and m.group(1) == "app":
                    problems.append(f"{rel}:{number}: {folder} includes app/ ({line.strip()}); app uses widgets, not the reverse")

    if "--graph" in argv:
        graph = {}
        for (a, b) in used:
            graph.setdefault(a, set()).add(b)
        for a in sorted(graph):
            print(f"{a}: {' '.join(sorted(graph[a]))}")
        for c in cycles(graph):
            print("cycle:", " ".join(sorted(c)))
        return 0

    for (a, b), where in sorted(used.items()):
        if a not in CORE_MODULES:
            problems.append(f"{where}: core/{a}/ is not a declared module (add it to CORE_MODULES in {argv[0]})")
        elif b not in CORE_MODULES:
            problems.append(f"{where}: includes core/{b}/, which is not a declared module")
        elif b not in CORE_MODULES[a]:
            problems.append(f"{where}: core/{a} includes core/{b}, which it is not declared to use "
                            f"(declare {a} -> {b} in CORE_MODULES if it belongs there)")
    declared = {a: set(bs) for a, bs in CORE_MODULES.items()}
    # The graph that counts: what is declared plus what is included, so a cycle shows either way.
    for (a, b) in used:
        declared.setdefault(a, set()).add(b)
    # Known cycles' own edges aside, any cycle left is new.
    def in_known(a, b):
        return any(a in known and b in known for known in KNOWN_CYCLES)
    rest = {a: {b for b in bs if not in_known(a, b)} for a, bs in declared.items()}
    for component in cycles(rest):
        edges = sorted(f"{a} -> {b} ({used.get((a, b), 'declared')})"
                       for a in component for b in rest.get(a, ()) if b in component)
        problems.append("core modules include each other in a cycle: " + ", ".join(sorted(component)) +
                        "\n    " + "\n    ".join(edges))
    for (a, bs) in sorted(CORE_MODULES.items()):
        for b in bs:
            if (a, b) not in used:
                print(f"note: {a} -> {b} is declared but no file of core/{a} includes core/{b}")
    for known in KNOWN_CYCLES:
        if not any(known <= c for c in cycles(declared)):
            print(f"note: the known cycle {' <-> '.join(sorted(known))} is gone: remove it from KNOWN_CYCLES")

    for p in problems:
        print("FAIL:", p)
    if not problems:
        print(f"ok: core and its tests have no Qt and include neither widgets/ nor app/; widgets and its tests include no app/; "
              f"{len(used)} module dependencies of core as declared, "
              + (f"no cycle but the {len(KNOWN_CYCLES)} known" if KNOWN_CYCLES else "no cycle"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
