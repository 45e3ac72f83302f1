#!/usr/bin/env python3
"""Finds module-level import loops between the files of each folder of a Rust source tree.

Usage: python3 scripts/import-loops.py [SRC]   (default: src)

For every folder with a `mod.rs`, each sibling file (`x.rs`, and `mod.rs` itself) is a node.
File A has an edge to sibling B when A's code (not its comments or strings) names B through
`use super::B::...`, a `super::B::...` path, a `crate::<folder>::B::...` path, or a name that
the folder's `mod.rs` re-exports from B (`pub use B::{Name, ...}`) or defines itself (then the
edge goes to `mod.rs`). Inside `mod.rs`, a path `B::...` outside its `pub use` re-export lines
is an edge to B. Inside an inline `mod tests { ... }`, `super::` names the file itself and
`super::super::` the folder. Test code counts: a unit test that reaches up into a higher file
is a loop too.

Prints every folder's cycles (one strongly connected component per line, with one path through
it) and exits 1 if there is any, 0 otherwise.
"""

import os
import re
import sys

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
DEF_RE = re.compile(
    r"\b(?:struct|enum|fn|trait|type|const|static|union|macro_rules!)\s+(" + IDENT + ")"
)


def strip_code(text):
    """The text with comments, string and char literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and not re.match(
            r"[A-Za-z0-9_]", text[i - 1] if i else " "
        ):
            m = re.match(r'r(#*)"', text[i:])
            end = '"' + m.group(1)
            j = text.find(end, i + len(m.group(0)))
            j = n if j < 0 else j + len(end)
            out.append(' ""' + "\n" * text.count("\n", i, j))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", text[i:])
            if m:
                out.append("' '")
                i += len(m.group(0))
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def top_items(group):
    """The first path segment of each top-level item of a `{a::b, C, d::{e, f}}` group."""
    items, depth, cur = [], 0, ""
    for c in group:
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        if c == "," and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += c
    items.append(cur)
    firsts = []
    for item in items:
        m = re.match(r"\s*(" + IDENT + ")", item)
        if m:
            firsts.append(m.group(1))
    return firsts


def after_path(code, pos):
    """The names a path continuing at `pos` (just after `prefix::`) starts with."""
    m = re.match(r"\s*\{", code[pos:])
    if m:
        depth, j = 0, pos
        while j < len(code):
            if code[j] == "{":
                depth += 1
            elif code[j] == "}":
                depth -= 1
                if depth == 0:
                    break
            j += 1
        return top_items(code[pos + len(m.group(0)) : j])
    m = re.match(r"\s*(" + IDENT + r"|\*)", code[pos:])
    return [m.group(1)] if m else []


def inline_mod_depth(code):
    """For each character offset, how many inline `mod x { ... }` blocks enclose it."""
    depth_at = [0] * (len(code) + 1)
    stack, mods = [], 0
    opener = re.compile(r"\bmod\s+" + IDENT + r"\s*\{")
    starts = {m.end() - 1 for m in opener.finditer(code)}
    for i, c in enumerate(code):
        if c == "{":
            stack.append(i in starts)
            mods += i in starts
        elif c == "}" and stack:
            mods -= stack.pop()
        depth_at[i] = mods
    return depth_at


def folder_graph(folder, modname):
    """The sibling-file graph of one folder: {file stem: {stems it uses}}."""
    files = sorted(f for f in os.listdir(folder) if f.endswith(".rs"))
    stems = [f[:-3] for f in files]
    children = [s for s in stems if s != "mod"]
    codes = {}
    for f, s in zip(files, stems):
        with open(os.path.join(folder, f), encoding="utf-8") as fh:
            codes[s] = strip_code(fh.read())

    # What mod.rs re-exports from which child, and what it defines itself.
    reexport, mod_defs = {}, set()
    mod_code = codes.get("mod", "")
    reexport_spans = []
    for m in re.finditer(r"\bpub(?:\s*\([^)]*\))?\s+use\s+(?:self::)?(" + IDENT + r")::", mod_code):
        child = m.group(1)
        end = mod_code.find(";", m.end())
        reexport_spans.append((m.start(), end))
        if child not in children:
            continue
        body = mod_code[m.end() : end]
        names = re.findall(IDENT, re.sub(r"\bas\s+", "", body))
        for name in names:
            reexport.setdefault(name, child)
        for alias in re.findall(r"\bas\s+(" + IDENT + ")", body):
            reexport[alias] = child
    if "mod" in codes:
        depth = inline_mod_depth(mod_code)
        for m in DEF_RE.finditer(mod_code):
            if depth[m.start()] == 0:
                mod_defs.add(m.group(1))

    def resolve(name):
        if name in children:
            return name
        if name in reexport:
            return reexport[name]
        if name in mod_defs:
            return "mod"
        return None

    graph = {s: set() for s in stems}
    folder_path = r"crate::" + r"::".join(modname) + r"::" if modname else None
    for s in stems:
        code = codes[s]
        depth = inline_mod_depth(code)
        targets = set()
        # `super::` at the file's top level names the folder (for mod.rs, the parent folder).
        if s != "mod":
            for m in re.finditer(r"(?<![A-Za-z0-9_:])((?:super::)+)", code):
                ups = m.group(1).count("super::")
                if ups != depth[m.start()] + 1:
                    continue
                for name in after_path(code, m.end()):
                    targets.add(resolve(name))
        if folder_path:
            for m in re.finditer(r"(?<![A-Za-z0-9_:])" + folder_path, code):
                for name in after_path(code, m.end()):
                    targets.add(resolve(name))
        if s == "mod":
            for m in re.finditer(r"(?<![A-Za-z0-9_:])(?:self::)?(" + IDENT + r")::", code):
                if m.group(1) not in children or depth[m.start()] != 0:
                    continue
                if any(a <= m.start() < b for a, b in reexport_spans):
                    continue
                targets.add(m.group(1))
        targets.discard(None)
        targets.discard(s)
        graph[s] = targets
    return graph


def cycles(graph):
    """The strongly connected components with more than one node (Tarjan), each sorted."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def a_cycle(graph, comp):
    """One closed path through a component, starting from its first node."""
    members = set(comp)
    start = comp[0]
    # Breadth-first from start back to start inside the component.
    prev, frontier = {}, [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & members):
                if w == start:
                    path = [v]
                    while path[-1] != start:
                        path.append(prev[path[-1]])
                    return list(reversed(path)) + [start]
                if w not in prev:
                    prev[w] = v
                    nxt.append(w)
        frontier = nxt
    return comp


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "src"
    found = False
    for root, dirs, files in sorted(os.walk(src)):
        dirs.sort()
        if "mod.rs" not in files:
            continue
        rel = os.path.relpath(root, src)
        modname = [] if rel == "." else rel.split(os.sep)
        graph = folder_graph(root, modname)
        for comp in cycles(graph):
            found = True
            path = " -> ".join(f + ".rs" for f in a_cycle(graph, comp))
            print(f"{root}: cycle among {{{', '.join(c + '.rs' for c in comp)}}}: {path}")
    if not found:
        print(f"no import loops in any folder of {src}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
