"""The rows of scripts/defaults.sh's table, one per engine, from one `twopalm verify` report.

Usage: defaults_row.py REPORT PLAN TASK STRATEGY PLANNING_S
"""

import json
import sys


def step_end(nominal, steps):
    """The nominal run's largest step-end distance and angle, each with its step."""
    ends = [(k, e) for k, e in enumerate(nominal.get("step_end_errors", [])) if e is not None]
    if not ends:
        return "none"
    k_mm, (mm, _) = max(ends, key=lambda ke: ke[1][0])
    k_deg, (_, deg) = max(ends, key=lambda ke: ke[1][1])
    lost = "" if len(ends) == steps else f", lost after step {ends[-1][0]}"
    return f"{mm:.2f} mm (step {k_mm}), {deg:.2f}° (step {k_deg}){lost}"


def main():
    report_path, plan_path, task, strategy, planning_s = sys.argv[1:6]
    report = json.load(open(report_path))
    plan = json.load(open(plan_path))
    steps = len(plan["steps"])
    kind = "funnel" if plan.get("funnel") is not None else "search"
    sections = []
    if "nominal" in report:
        sections.append(("rapier2d-f64", report["nominal"], report["monte_carlo"]))
    if "box2d" in report:
        b = report["box2d"]
        sections.append(("Box2D v3", b["nominal"], b["monte_carlo"]))
    for engine, nominal, study in sections:
        outcome = "ends on the goal edge" if nominal["success"] else f"fails: {nominal['failure']}"
        lo, hi = study["ci95"]
        print(
            f"| {task} | {strategy} | {kind}, {steps} steps | {planning_s} s | {engine} | {outcome} "
            f"| {step_end(nominal, steps)} | {study['successes']}/{study['trials']} "
            f"| {100 * lo:.1f}–{100 * hi:.1f}% |"
        )


if __name__ == "__main__":
    main()
