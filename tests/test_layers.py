"""The layering of src/, from the build's object files: an edge A -> B for
every function file A calls that file B defines (read with nm, so that
calls made through a header's inline functions count as the caller's).
- Each layer calls only the layers below it: util < engine < analysis <
  lab < io < plot < cli, as CMakeLists.txt's layer libraries link.
- No two files call into each other in a loop (no strongly connected
  component of more than one file).
Needs the build folder (ROLLCD_BUILD_DIR) and nm."""
import collections
import glob
import os
import shutil
import subprocess
import sys

build = os.environ.get("ROLLCD_BUILD_DIR")
if not build or not shutil.which("nm"):
    print("skipped: no ROLLCD_BUILD_DIR or no nm")
    sys.exit(77)
source = os.environ.get("ROLLCD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
# An object whose source is gone (moved since that build) is left out.
objects = [
    path
    for path in glob.glob(os.path.join(build, "CMakeFiles", "rollcd_*.dir", "src", "**", "*.o"), recursive=True)
    if os.path.exists(os.path.join(source, "src", path.split(os.sep + "src" + os.sep, 1)[1][: -len(".o")]))
]
RANK = {"util": 0, "engine": 1, "analysis": 2, "lab": 3, "io": 4, "plot": 5, "cli": 6}
if len(objects) < 40:
    print(f"FAIL: only {len(objects)} object files of src/ under {build}")
    sys.exit(1)

defined, undefined = {}, {}
for path in objects:
    name = "src/" + path.split(os.sep + "src" + os.sep, 1)[1][: -len(".c.o")] + ".c"
    listing = subprocess.run(["nm", path], capture_output=True, text=True, check=True).stdout
    for line in listing.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[1] in "TDBR":
            defined[fields[2]] = name
        elif len(fields) == 2 and fields[0] == "U":
            undefined.setdefault(name, set()).add(fields[1])

calls = collections.defaultdict(set)
reasons = collections.defaultdict(set)
for caller, symbols in undefined.items():
    for symbol in symbols:
        callee = defined.get(symbol) or defined.get(symbol.split(".")[0])
        if callee and callee != caller:
            calls[caller].add(callee)
            reasons[(caller, callee)].add(symbol)
if sum(len(v) for v in calls.values()) < 40:
    print("FAIL: too few calls between files found: is nm reading the objects?")
    sys.exit(1)

failed = False
for caller in sorted(calls):
    for callee in sorted(calls[caller]):
        a, b = caller.split("/")[1], callee.split("/")[1]
        if a != b and not RANK[b] < RANK[a]:
            print(f"FAIL: {caller} ({a}) calls {callee} ({b}): {', '.join(sorted(reasons[(caller, callee)])[:5])}")
            failed = True

# Tarjan's strongly connected components, iteratively.
index, low, on_stack, stack, components = {}, {}, set(), [], []
counter = 0
for root in sorted(set(calls) | {c for v in calls.values() for c in v}):
    if root in index:
        continue
    work = [(root, iter(sorted(calls[root])))]
    index[root] = low[root] = counter
    counter += 1
    stack.append(root)
    on_stack.add(root)
    while work:
        node, children = work[-1]
        advanced = False
        for child in children:
            if child not in index:
                index[child] = low[child] = counter
                counter += 1
                stack.append(child)
                on_stack.add(child)
                work.append((child, iter(sorted(calls[child]))))
                advanced = True
                break
            if child in on_stack:
                low[node] = min(low[node], index[child])
        if advanced:
            continue
        work.pop()
        if work:
            low[work[-1][0]] = min(low[work[-1][0]], low[node])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                components.append(sorted(component))

if components:
    for component in components:
        print("FAIL: these files call each other in a loop:", ", ".join(component))
        for a in component:
            for b in sorted(calls[a]):
                if b in component:
                    print(f"  {a} -> {b}: {', '.join(sorted(reasons[(a, b)])[:5])}")
    sys.exit(1)
if failed:
    sys.exit(1)
print(f"ok: every layer calls only those below it; {len(objects)} files, {sum(len(v) for v in calls.values())} calls between them, no loop")
