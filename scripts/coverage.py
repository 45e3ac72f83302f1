#!/usr/bin/env python3
"""The coverage table of a batch: Markdown, by family and overall, from `twopalm batch`'s
results (JSON Lines).

    python3 scripts/coverage.py results.jsonl [more.jsonl ...] > table.md

A task's family is its name's parts before the first one that is a number
(`trapezoid-0.3-0.8-e0-e2` is `trapezoid`, `random-frac-7-3` is `random-frac`; see
scripts/corpus.py). "Funnel plans" counts the plans the funnel planner made (the result
line's `planner`); the others are the certified search's. "No plan" is split by the result
line's `no_plan_class`. The last three columns count plans executed with `--verify N`,
those of them with at least 95% of their trials successful in every engine that ran (the
line's `successes` is the engine where fewest succeeded), and the trials that succeeded,
summed over the engines; they read "–" when no plan was executed. Standard library only.
"""

import json
import sys
from collections import OrderedDict

# The no-plan classes, in the columns they are counted in.
COLUMNS = OrderedDict(
    [
        ("search exhausted", {"search_exhausted"}),
        ("budget hit", {"expansion_budget", "time_budget", "memory_budget"}),
        ("edge over palm", {"start_edge_too_long"}),
        ("no catch", {"no_catch"}),
        ("tilt tips", {"tilt_does_not_slide"}),
        ("other no plan", {"start_unstable", "no_push", "bad_option", "motion", "no_funnel"}),
    ]
)

# A plan counts as executing well at this success rate or above.
WELL = 0.95


def is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def family(name):
    parts = []
    for p in (name or "?").split("-"):
        if is_number(p):
            break
        parts.append(p)
    return "-".join(parts) or "?"


def empty():
    return {"tasks": 0, "plans": 0, "funnel": 0, "invalid": 0, "executed": 0, "well": 0, "trials": 0,
            "successes": 0, **{c: 0 for c in COLUMNS}}


def count(row, r):
    row["tasks"] += 1
    outcome = r["outcome"]
    if outcome == "plan" and r.get("checked"):
        row["plans"] += 1
        row["funnel"] += int(r.get("planner") == "funnel")
        if r.get("trials"):
            # Lines from before there were two engines name none: rapier alone ran.
            by_engine = r.get("engine_successes") or {"rapier": r["successes"]}
            row["executed"] += 1
            row["trials"] += r["trials"] * len(by_engine)
            row["successes"] += sum(by_engine.values())
            row["well"] += int(r["successes"] >= WELL * r["trials"])
    elif outcome == "invalid":
        row["invalid"] += 1
    elif outcome == "no_plan":
        cls = r.get("no_plan_class") or ""
        for column, classes in COLUMNS.items():
            if cls in classes:
                row[column] += 1
                break
        else:
            row["other no plan"] += 1
    else:
        # A plan that failed the certificate checker: a bug, shown as invalid rather than
        # counted as a plan.
        row["invalid"] += 1


def table(results):
    rows = OrderedDict()
    total = empty()
    for r in results:
        f = family(r.get("name"))
        count(rows.setdefault(f, empty()), r)
        count(total, r)
    executed_any = total["executed"] > 0
    head = (["family", "tasks", "plans", "funnel plans"] + list(COLUMNS) + ["invalid"]
            + ["plans executed", f"≥ {WELL:.0%} success", "trials succeeded"])
    lines = ["| " + " | ".join(head) + " |",
             "|" + "|".join(["---"] + ["---:"] * (len(head) - 1)) + "|"]

    def cells(name, row):
        out = [name, str(row["tasks"]), str(row["plans"]), str(row["funnel"])]
        out += [str(row[c]) for c in COLUMNS]
        out.append(str(row["invalid"]))
        if executed_any:
            out += [str(row["executed"]), str(row["well"]),
                    f"{row['successes']}/{row['trials']}"]
        else:
            out += ["–", "–", "–"]
        return "| " + " | ".join(out) + " |"

    for name, row in rows.items():
        lines.append(cells(name, row))
    lines.append(cells("**all**", total))
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: scripts/coverage.py RESULTS.jsonl [MORE.jsonl ...]")
    results = []
    for path in sys.argv[1:]:
        with open(path, encoding="utf-8") as f:
            results += [json.loads(line) for line in f if line.strip()]
    # Input order, not completion order: the batch writes lines as tasks finish.
    results.sort(key=lambda r: r["line"])
    sys.stdout.write(table(results))


if __name__ == "__main__":
    main()
