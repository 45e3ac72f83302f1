#!/usr/bin/env python3
"""The benchmark corpus: the tasks of fixtures/corpus/tasks.jsonl, one task JSON per line.

    python3 scripts/corpus.py > fixtures/corpus/tasks.jsonl

reproduces the committed file byte for byte. Everything here is fixed: the random parts come
from `twopalm generate --count 60 --seed 7` (run as $TWOPALM, default
`cargo run --release --quiet --`), and the rest is arithmetic on exact fractions, so the
output depends on nothing else. `--check` compares the output with the committed file instead
of printing it (exit 1 on any difference).

A task's name is FAMILY-MU1-MU2-eSTART-eGOAL (the random ones: random-7-K and
random-frac-7-K); scripts/coverage.py groups results by FAMILY, the name's parts before the
first one that is a number. Each named family is planned at three friction pairs over every
start/goal pair of distinct stable edges, stability decided exactly as `twopalm check` does:
the centre of mass projects strictly inside the edge (docs/MECHANICS.md). No Python package
beyond the standard library is needed.
"""

import json
import math
import os
import shlex
import subprocess
import sys
from fractions import Fraction as F

# The friction pairs (palm 1, palm 2) every named family is planned at, as decimal text:
# read exactly by twopalm, so the text is the value.
FRICTIONS = [("0.3", "0.8"), ("0.5", "0.5"), ("0.8", "0.3")]

# The random parts: `twopalm generate --count RANDOM_COUNT --seed RANDOM_SEED`.
RANDOM_SEED = 7
RANDOM_COUNT = 60
# How many of them also appear scaled and shifted onto a 0.01 mm grid off the integers.
FRACTIONAL_COUNT = 30


def decimal(x):
    """x as finite decimal text; every coordinate here lies on a 0.01 mm grid."""
    scaled = x * 100
    if scaled.denominator != 1:
        raise ValueError(f"{x} is not a multiple of 0.01")
    n = scaled.numerator
    sign = "-" if n < 0 else ""
    whole, cents = divmod(abs(n), 100)
    if cents == 0:
        return f"{sign}{whole}"
    return f"{sign}{whole}.{cents:02d}".rstrip("0")


def centroid(vertices):
    """The exact centroid of a polygon (shoelace)."""
    area2 = F(0)
    cx = F(0)
    cy = F(0)
    n = len(vertices)
    for k in range(n):
        (x0, y0), (x1, y1) = vertices[k], vertices[(k + 1) % n]
        cross = x0 * y1 - x1 * y0
        area2 += cross
        cx += (x0 + x1) * cross
        cy += (y0 + y1) * cross
    return (cx / (3 * area2), cy / (3 * area2))


def stable_edges(vertices, com):
    """The edges the part rests on: the centre of mass projects strictly inside the edge."""
    out = []
    n = len(vertices)
    for k in range(n):
        (ax, ay), (bx, by) = vertices[k], vertices[(k + 1) % n]
        ex, ey = bx - ax, by - ay
        foot = ((com[0] - ax) * ex + (com[1] - ay) * ey) / (ex * ex + ey * ey)
        if 0 < foot < 1:
            out.append(k)
    return out


def task_line(name, description, vertices, mu, start, goal, com=None):
    """One task as a line of JSON, numbers as exact decimal text."""
    points = ", ".join(f"[{decimal(x)}, {decimal(y)}]" for x, y in vertices)
    part = f'"vertices_mm": [{points}]'
    if com is not None:
        part += f', "center_of_mass_mm": [{decimal(com[0])}, {decimal(com[1])}]'
    return (
        f'{{"name": {json.dumps(name)}, "description": {json.dumps(description)}, '
        f'"part": {{{part}}}, "friction": {{"palm1": {mu[0]}, "palm2": {mu[1]}}}, '
        f'"start_edge": {start}, "goal_edge": {goal}}}'
    )


def regular(n, radius):
    """A regular n-gon of circumradius `radius` mm, edge 0 at the bottom, vertices rounded to
    0.01 mm symmetrically about the vertical, so that edge 0 is exactly horizontal (as
    twopalm's own regular_polygon rounds)."""
    out = []
    for k in range(n):
        t = math.pi * (2 * k - 1) / n
        out.append(
            (
                F(round(radius * 100 * math.sin(t)), 100),
                F(round(-radius * 100 * math.cos(t)), 100),
            )
        )
    return out


def points(*xy):
    return [(F(str(x)), F(str(y))) for x, y in xy]


# The named families: name, what it is, vertices (counter-clockwise, mm).
FAMILIES = [
    ("right-50x20", "a right triangle, legs 50 and 20 mm", points((0, 0), (50, 0), (0, 20))),
    ("right-60x40", "a right triangle, legs 60 and 40 mm", points((0, 0), (60, 0), (0, 40))),
    (
        "right-40x30",
        "a right triangle, legs 40 and 30 mm (hypotenuse 50 mm, every edge of rational length)",
        points((0, 0), (40, 0), (0, 30)),
    ),
    (
        "isosceles-60x40",
        "an isosceles triangle, base 60 mm, height 40 mm (sides 50 mm)",
        points((0, 0), (60, 0), (30, 40)),
    ),
    (
        "isosceles-48x10",
        "a flat isosceles triangle, base 48 mm, height 10 mm (sides 26 mm)",
        points((0, 0), (48, 0), (24, 10)),
    ),
    (
        "trapezoid",
        "a trapezoid, (0,0) (80,0) (60,30) (15,30)",
        points((0, 0), (80, 0), (60, 30), (15, 30)),
    ),
    (
        "slab-100x8",
        "a thin slab, 100 by 8 mm (aspect 12.5)",
        points((0, 0), (100, 0), (100, 8), (0, 8)),
    ),
    (
        "slab-120x10",
        "a thin slab, 120 by 10 mm (aspect 12), longer than the 100 mm palms",
        points((0, 0), (120, 0), (120, 10), (0, 10)),
    ),
    ("square-40x40", "a square, 40 mm", points((0, 0), (40, 0), (40, 40), (0, 40))),
    (
        "hexagon-r25",
        "a regular hexagon of circumradius 25 mm, vertices rounded to 0.01 mm",
        regular(6, 25.0),
    ),
    (
        "octagon-r25",
        "a regular octagon of circumradius 25 mm, vertices rounded to 0.01 mm",
        regular(8, 25.0),
    ),
    (
        "lquad-a",
        "an L-like convex quadrilateral, (0,0) (80,0) (40,21) (0,40): nearly straight at (40,21)",
        points((0, 0), (80, 0), (40, 21), (0, 40)),
    ),
    (
        "lquad-b",
        "an L-like convex quadrilateral, (0,0) (50,0) (50,30) (24.5,16): nearly straight at "
        "(24.5,16)",
        points((0, 0), (50, 0), (50, 30), (24.5, 16)),
    ),
    (
        "figure3",
        "the paper's Figure 3 block, 83 by 18 mm (fixtures/figure3.json)",
        points((0, 0), (83, 0), (83, 18), (0, 18)),
    ),
    (
        "figure4",
        "the paper's Figure 4 five-sided wooden block (fixtures/figure4.json)",
        points((0, 0), (51, 0), (57, 18), (33, 27), (-8, 7)),
    ),
]

# Hexagons and octagons: their every pair would be 90 and 168 tasks. The rounded hexagon is
# symmetric under a half turn and the octagon under a quarter turn, which map edge 0 onto
# every other edge of rational length (the horizontal and vertical ones) and edge 1 onto
# every other edge of irrational length (on which the part rests at an orientation of
# irrational tan-half). So they start on edge 0 and edge 1 only, each with every other
# stable goal: one start of each kind.
STARTS = {"hexagon-r25": [0, 1], "octagon-r25": [0, 1]}

# Centres of mass off the centroid: family, offset from the centroid (mm, rounded onto the
# 0.01 mm grid after adding), planned at μ 0.5/0.5 over the pairs stable with that centre.
OFF_CENTRE = [
    ("trapezoid", (F(3), F(2))),
    ("slab-100x8", (F(-4), F(1))),
    ("right-60x40", (F(2), F(-2))),
    ("figure4", (F(-3), F(1))),
    ("lquad-a", (F(4), F(3))),
    ("square-40x40", (F(5), F(-3))),
]


def on_grid(x):
    return F(round(x * 100), 100)


def named_tasks():
    lines = []
    for family, what, vertices in FAMILIES:
        com = centroid(vertices)
        stable = stable_edges(vertices, com)
        starts = STARTS.get(family, stable)
        for mu in FRICTIONS:
            for s in starts:
                for g in stable:
                    if s == g or s not in stable:
                        continue
                    name = f"{family}-{mu[0]}-{mu[1]}-e{s}-e{g}"
                    description = (
                        f"{what}; centre of mass at the centroid; mu1 {mu[0]}, mu2 {mu[1]}; "
                        f"edge {s} to edge {g}"
                    )
                    lines.append(task_line(name, description, vertices, mu, s, g))
    by_name = {f: (w, v) for f, w, v in FAMILIES}
    mu = ("0.5", "0.5")
    for family, (dx, dy) in OFF_CENTRE:
        what, vertices = by_name[family]
        c = centroid(vertices)
        com = (on_grid(c[0] + dx), on_grid(c[1] + dy))
        stable = stable_edges(vertices, com)
        for s in stable:
            for g in stable:
                if s == g:
                    continue
                name = f"{family}-offcom-{mu[0]}-{mu[1]}-e{s}-e{g}"
                description = (
                    f"{what}; centre of mass at ({decimal(com[0])}, {decimal(com[1])}), "
                    f"off the centroid by about ({dx}, {dy}) mm; mu1 {mu[0]}, mu2 {mu[1]}; "
                    f"edge {s} to edge {g}"
                )
                lines.append(task_line(name, description, vertices, mu, s, g, com))
    return lines


def random_tasks():
    """The random parts of `twopalm generate`, renamed and described, and the first
    FRACTIONAL_COUNT of them scaled by 0.7 and shifted by (0.13, 0.05) mm: the same shapes
    off the integer grid, with the same edges stable."""
    command = shlex.split(os.environ.get("TWOPALM", "cargo run --release --quiet --"))
    generated = subprocess.run(
        command
        + ["generate", "--count", str(RANDOM_COUNT), "--seed", str(RANDOM_SEED)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    lines = []
    fractional = []
    for k, text in enumerate(generated, start=1):
        task = json.loads(text, parse_float=str)
        vertices = [(F(x), F(y)) for x, y in task["part"]["vertices_mm"]]
        mu = (task["friction"]["palm1"], task["friction"]["palm2"])
        s, g = task["start_edge"], task["goal_edge"]
        how = (
            f"twopalm generate --count {RANDOM_COUNT} --seed {RANDOM_SEED}, task {k}: "
            f"{len(vertices)} vertices"
        )
        lines.append(
            task_line(
                f"random-{RANDOM_SEED}-{k}",
                f"{how}, integer mm; mu1 {mu[0]}, mu2 {mu[1]}; edge {s} to edge {g}",
                vertices,
                mu,
                s,
                g,
            )
        )
        if k <= FRACTIONAL_COUNT:
            moved = [(x * F(7, 10) + F(13, 100), y * F(7, 10) + F(5, 100)) for x, y in vertices]
            fractional.append(
                task_line(
                    f"random-frac-{RANDOM_SEED}-{k}",
                    f"{how}, scaled by 0.7 and shifted by (0.13, 0.05) mm; mu1 {mu[0]}, "
                    f"mu2 {mu[1]}; edge {s} to edge {g}",
                    moved,
                    mu,
                    s,
                    g,
                )
            )
    return lines + fractional


def corpus():
    return "".join(line + "\n" for line in named_tasks() + random_tasks())


def main():
    text = corpus()
    if sys.argv[1:] == ["--check"]:
        path = os.path.join(os.path.dirname(__file__), "..", "fixtures", "corpus", "tasks.jsonl")
        with open(path, encoding="utf-8") as f:
            if f.read() != text:
                print(f"{path} differs from what scripts/corpus.py writes", file=sys.stderr)
                sys.exit(1)
        print(f"{path}: reproduced ({text.count(chr(10))} tasks)", file=sys.stderr)
        return
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
