#!/usr/bin/env python3
"""Why the search certifies no motion out of its catch: for every task of a batch whose answer
is "search exhausted" with 0 motions certified, plans it again with `-vv` and sorts the
candidate motions refused out of the catch by their reason. Writes a Markdown section.

    python3 scripts/refusals.py TWOPALM TASKS.jsonl RESULTS.jsonl [more.jsonl ...] > part.md

TWOPALM is the binary, TASKS the batch's input (results name their line in it). Each task is
planned as `twopalm -vv plan TASK --strategy search --simulate none`: the candidates out of
the catch are refused before any step is simulated, so the judge does not change them.
Standard library only.
"""

import json
import os
import re
import subprocess
import sys
import tempfile
from collections import Counter, OrderedDict

# A refusal's reason, in the order they are tested: the label first.
KINDS = OrderedDict(
    [
        ("leaves equilibrium at once", re.compile(r"has label \w+: the part cannot be held")),
        ("REGRIP of a palm while the other lies flush", re.compile(r"lies flush on edge \d+ while palm")),
        ("a contact leaves its palm", re.compile(r"contact would be|a contact leaves palm")),
        ("the palms come too close", re.compile(r"the palms would come")),
        ("a rotation changes a contact", re.compile(r"the rotation changes a contact")),
        ("both palms on one vertex", re.compile(r"both palms would touch vertex")),
    ]
)


def family(name):
    parts = []
    for p in (name or "?").split("-"):
        try:
            float(p)
            break
        except ValueError:
            parts.append(p)
    return "-".join(parts) or "?"


def refusals(twopalm, task_text, scratch):
    task = os.path.join(scratch, "task.json")
    with open(task, "w") as f:
        f.write(task_text)
    out = subprocess.run(
        [twopalm, "-vv", "plan", task, "--strategy", "search", "--simulate", "none",
         "-o", os.path.join(scratch, "p.json"), "--svg", os.path.join(scratch, "p.svg"),
         "--html", os.path.join(scratch, "p.html")],
        capture_output=True, text=True, timeout=600,
    )
    kinds = Counter()
    for line in out.stderr.splitlines():
        if "refused" not in line:
            continue
        for kind, pattern in KINDS.items():
            if pattern.search(line):
                kinds[kind] += 1
                break
        else:
            kinds["other"] += 1
    return kinds


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    twopalm, tasks_path, result_paths = argv[1], argv[2], argv[3:]
    with open(tasks_path) as f:
        tasks = {i + 1: line for i, line in enumerate(f)}
    results = []
    for p in result_paths:
        with open(p) as f:
            results += [json.loads(line) for line in f if line.strip()]
    exhausted = [r for r in results if r.get("no_plan_class") == "search_exhausted"]
    stuck = sorted((r for r in exhausted if " 0 motions certified" in (r.get("reason") or "")),
                   key=lambda r: r["line"])
    by_kinds = Counter()
    families = Counter()
    with tempfile.TemporaryDirectory() as scratch:
        for r in stuck:
            kinds = refusals(twopalm, tasks[r["line"]], scratch)
            by_kinds[tuple(k for k in list(KINDS) + ["other"] if kinds[k])] += 1
            families[family(r["name"])] += 1
    print("## Why no motion is certified out of the catch")
    print()
    print("Written by `scripts/refusals.py` (run by `scripts/coverage.sh`). Of the "
          f"{len(exhausted)} tasks whose search was exhausted, {len(stuck)} certified no motion "
          "at all: the search expanded only its catches. Each was planned again with `-vv`, "
          "and the candidate motions out of its catch refused were sorted by reason. A task "
          "counts under the set of reasons its refusals had.")
    print()
    if by_kinds:
        print("| reasons of the refusals out of the catch | tasks |")
        print("|---|---:|")
        for kinds, n in by_kinds.most_common():
            print(f"| {'; '.join(kinds) or 'none logged'} | {n} |")
        print()
        print("By family: " + ", ".join(f"{f} {n}" for f, n in families.most_common()) + ".")
        print()
    print("What the reasons mean. After the TILT, palm 1 lies flush on the start edge and palm "
          "2 touches a vertex off it. *Leaves equilibrium at once*: a REGRIP of palm 1 or a "
          "ROTATE takes palm 1 off the edge onto one of its vertices, and the two vertex "
          "contacts left cannot hold the part there. *REGRIP of a palm while the other lies "
          "flush*: palm 2 turning about its vertex while palm 1 keeps the edge, certified "
          "along the edge and vertex contacts' own boundary polynomials (docs/MECHANICS.md "
          "§6) and refused under this name only where a set of contact forces the label "
          "tests spans only a plane all along the turn (`Rejection::StillPalmFlush`); where "
          "its label leaves equilibrium it counts under the first reason. *Both palms on one "
          "vertex*: palm 2 turns onto an end of the edge palm 1 lies on.")


if __name__ == "__main__":
    main(sys.argv)
