#!/usr/bin/env python3
"""The repository's include rules, checked (ctest layout_includes), and its include graph, counted.

Rules (a violation prints the file, the line and the rule, and exits 1):
  1. Nothing under include/, opensim/, cuda/, python/, bench/ or support/ includes a file under
     apps/ or examples/ (the library, its bindings and benchmarks never depend on a product).
  2. apps/ include only public library headers (no detail/ folder) and, by relative path, only
     their own files under apps/ (and the tests' helpers.hpp from a test).
  3. The core layers (core, execution, geometry, mesh, tree, query, contact) never include a
     module (synthetic, remeshing, wrapping, knee, opensim) or the CUDA back end, and a layer includes only the
     layers below it (core lowest).
  4. The library's rooms (folders of headers and sources) form no cycle.

The graph: a room is a folder of library code (include/raycontact/* with its detail/ folder,
opensim/include/raycontact/opensim, cuda/include/raycontact/cuda, cuda/src); an arrow joins two
rooms when a file of one includes a file of the other; a room's floor is the length of the longest
chain of arrows below it; an arrow back up goes from a core layer to a layer above it.

    check_layout.py ROOT          check ROOT, print the counts
    check_layout.py --self-test   plant one violation of each rule in a copy and expect it caught
"""
import os
import re
import shutil
import sys
import tempfile

SOURCE = (".hpp", ".h", ".cpp", ".cu", ".cuh")
INCLUDE_ROOTS = ("include", "opensim/include", "simbody/include", "mujoco/include", "cuda/include", "support")
LIBRARY = ("include", "opensim", "simbody", "mujoco", "cuda", "python", "bench", "support")
CORE_LAYERS = ("core", "execution", "geometry", "mesh", "tree", "query", "contact")
MODULES = ("synthetic", "remeshing", "wrapping", "knee", "opensim", "simbody", "mujoco")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SKIP_DIRS = {".git", "data", "corpus", "build", "__pycache__"}


def sources(root):
    for top in ("include", "opensim", "simbody", "mujoco", "cuda", "python", "bench", "support", "apps", "examples", "tests"):
        base = os.path.join(root, top)
        for d, dirs, files in os.walk(base):
            dirs[:] = [x for x in dirs if x not in SKIP_DIRS and not x.startswith("build")]
            for f in files:
                if f.endswith(SOURCE):
                    yield os.path.relpath(os.path.join(d, f), root)


def resolve(root, rel, kind, name):
    """The repository path an include names, or None (a system or third-party header)."""
    candidates = []
    if kind == '"':
        candidates.append(os.path.join(os.path.dirname(rel), name))
    candidates += [os.path.join(r, name) for r in INCLUDE_ROOTS]
    for c in candidates:
        c = os.path.normpath(c)
        if os.path.isfile(os.path.join(root, c)):
            return c
    return None


def room_of(path):
    """The library room of a repository path, or None (a detail/ folder is its parent's room)."""
    parts = [p for p in path.split("/") if p != "detail"]
    if parts[0] == "cuda":
        return "cuda/src" if parts[1] == "src" else ("cuda" if parts[1] == "include" else None)
    if parts[0] in ("opensim", "simbody", "mujoco") and len(parts) > 1 and parts[1] == "include":
        sub = parts[4:-1]
        return "/".join([parts[0]] + sub)
    if parts[0] == "include":
        sub = parts[2:-1]
        return "/".join(sub) if sub else "umbrella"
    return None


def layer_of(room):
    return room.split("/")[0] if room else None


def check(root):
    problems = []
    edges = {}
    for rel in sources(root):
        top = rel.split("/")[0]
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as fh:
            lines = fh.readlines()
        for no, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, name = m.groups()
            target = resolve(root, rel, kind, name)
            where = f"{rel}:{no}: #include {kind}{name}{'>' if kind == '<' else kind}"
            if target is None:
                if kind == '"' and ".." in name:
                    problems.append(f"{where}: names a file that does not exist")
                continue
            ttop = target.split("/")[0]
            if top in LIBRARY and ttop in ("apps", "examples"):
                problems.append(f"{where}: rule 1, {top}/ must not include {ttop}/ (a product)")
            if top == "apps":
                if "/detail/" in target and ttop in ("include", "opensim", "simbody", "mujoco", "cuda"):
                    problems.append(f"{where}: rule 2, apps include only public headers (promote it)")
                allowed = ("apps", "include", "opensim", "simbody", "mujoco", "cuda", "support")
                test_helper = target == "tests/helpers.hpp" and os.path.basename(rel).startswith("test_")
                if ttop not in allowed and not test_helper:
                    problems.append(f"{where}: rule 2, apps include nothing under {ttop}/")
            src_room, dst_room = room_of(rel), room_of(target)
            if src_room and dst_room and src_room != dst_room:
                edges.setdefault(src_room, set()).add(dst_room)
                a, b = layer_of(src_room), layer_of(dst_room)
                if a in CORE_LAYERS:
                    if b in MODULES or b in ("cuda", "cuda/src"):
                        problems.append(f"{where}: rule 3, core layer {a} must not include module {b}")
                    elif b in CORE_LAYERS and CORE_LAYERS.index(b) > CORE_LAYERS.index(a):
                        problems.append(f"{where}: rule 3, arrow back up: layer {a} includes layer {b} above it")
    rooms = set(edges) | {r for v in edges.values() for r in v}
    for rel in sources(root):
        if room_of(rel):
            rooms.add(room_of(rel))
    # Cycles (rule 4) by depth-first search; floors by the longest chain below each room.
    state, floor, cycles = {}, {}, []

    def visit(r, stack):
        state[r] = 1
        best = 0
        for d in sorted(edges.get(r, ())):
            if state.get(d) == 1:
                cycles.append(stack[stack.index(d):] + [d])
                continue
            if state.get(d) != 2:
                visit(d, stack + [d])
            best = max(best, floor.get(d, 0) + 1)
        state[r] = 2
        floor[r] = best

    for r in sorted(rooms):
        if r not in state:
            visit(r, [r])
    for c in cycles:
        problems.append("rule 4, a cycle of rooms: " + " -> ".join(c))
    back_up = sum(1 for p in problems if "arrow back up" in p)
    arrows = sum(len(v) for v in edges.values())
    floors = 1 + max(floor.values()) if floor else 0
    print(f"include graph: {len(rooms)} rooms on {floors} floors, {arrows} arrows, "
          f"{back_up} arrows back up, {len(cycles)} cycles")
    return problems


def self_test():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    plants = {
        "bench/zz_rule1.cpp": '#include "../apps/gait/knee.hpp"\n',
        "apps/zz_rule2.cpp": "#include <raycontact/contact/detail/face_kernel.hpp>\n",
        "apps/zz_rule2b.cpp": '#include "../bench/keep_freed_memory.hpp"\n',
        "include/raycontact/geometry/zz_rule3.hpp": '#include "../contact/depth.hpp"\n',
        "include/raycontact/core/zz_rule3b.hpp": '#include "../synthetic/generate.hpp"\n',
        "include/raycontact/mesh/zz_rule4.hpp": '#include "../core/zz_rule4.hpp"\n',
        "include/raycontact/core/zz_rule4.hpp": '#include "../mesh/zz_rule4.hpp"\n',
    }
    expect = ["rule 1", "rule 2, apps include only public", "rule 2, apps include nothing",
              "arrow back up", "must not include module", "rule 4"]
    with tempfile.TemporaryDirectory() as tmp:
        copy = os.path.join(tmp, "repo")
        def ignore(d, names):  # the sources only: no history, data, images or build folders
            top = os.path.normpath(d) == root
            return [n for n in names if n in (".git", "data", "corpus", "img")
                    or (top and n.startswith("build")) or n.endswith((".png", ".svg"))]
        shutil.copytree(root, copy, ignore=ignore)
        clean = check(copy)
        if clean:
            print("self-test: the tree itself is not clean:\n  " + "\n  ".join(clean))
            return 1
        for path, text in plants.items():
            with open(os.path.join(copy, path), "w") as fh:
                fh.write(text)
        found = check(copy)
        missing = [e for e in expect if not any(e in p for p in found)]
        if missing:
            print("self-test: planted violations not caught: " + ", ".join(missing))
            return 1
        print(f"self-test: all {len(expect)} planted violations caught ({len(found)} problems)")
    return 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__)
        return 2
    problems = check(argv[1])
    for p in problems:
        print(p)
    print("layout ok" if not problems else f"layout: {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
