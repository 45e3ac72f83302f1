#!/usr/bin/env python3
"""Checks that every table of measured figures in README.md and docs/*.md names the commit it
came from. It does not re-run anything: it reads the Markdown.

The rule:

- A table is a Markdown table outside fenced code: a line starting with `|` followed by a
  delimiter line (`|---|---|`).
- Every table is a figure table unless the comment `<!-- not-figures -->` stands on its own
  line just before it: directly above it, or above the one paragraph (its caption) that sits
  directly above it. Reference tables (label codes, modules, flags) carry that comment.
- A figure table names its commit when one of these holds a commit hash:
  * its caption: the one paragraph directly above it (consecutive lines of text, ended by
    a blank line, a heading, a table or a fence), and its own header row;
  * the heading of its section and of each section that contains it;
  * the `<!-- NAME begin -->` ... `<!-- NAME end -->` marker block around it, if any;
  * the file's stamp: the text before its first `##` heading and its first table, when
    that text names a commit and says "Written by" or names a script (`scripts/....sh` or
    `.py`), as a file written whole by a script or a command does
    (`docs/performance-figures.md`, `docs/compare-table.md`);
  * its own rows, when it has a column headed `commit` and every row names one there (a
    table of measurements after each of several commits).
- A commit hash is 7 to 40 lower-case hex digits standing alone, with at least one digit
  and one letter, or any such run right after the word "commit". When git is at hand, each
  hash found must also name a commit of this repository (`git cat-file -e HASH^{commit}`),
  which needs the history (a shallow clone does not have it); `--no-git` skips that.
- It cannot tell whose commit a caption names: a caption that cites another run's commit
  passes. Captions say which commit is the table's own.
- A script name (`scripts/....sh` or `.py`) alone is not enough: it says how to measure
  again, not what was measured. A failure names the script when the caption has one. A
  table whose commit is not known says so in its caption ("commit not recorded; rerun
  scripts/X.sh") and keeps failing here until it is measured again.

Exit status 0 when every figure table names its commit, 1 otherwise; each failure is printed
as FILE:LINE with the table's header.

Usage: scripts/figure-commits.py [--no-git] [--verbose] [--self-test] [FILE.md ...]
(default: README.md docs/*.md; --verbose also prints the commits each passing table names;
--self-test checks the rule on small made-up documents and exits)
"""

import glob
import os
import re
import subprocess
import sys

NOT_FIGURES = "<!-- not-figures -->"
VERBOSE = False
HEADING = re.compile(r"^(#{1,6})\s")
FENCE = re.compile(r"^\s{0,3}(```|~~~)")
TABLE_ROW = re.compile(r"^\s{0,3}\|")
DELIMITER = re.compile(r"^\s{0,3}\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")
HEX = re.compile(r"(?<![0-9A-Za-z])([0-9a-f]{7,40})(?![0-9A-Za-z])")
AFTER_COMMIT = re.compile(r"\bcommits?\s+([0-9a-f]{7,40})(?![0-9A-Za-z])", re.IGNORECASE)
SCRIPT = re.compile(r"scripts/[\w./-]+\.(?:sh|py)\b")
BEGIN = re.compile(r"^\s*<!--\s*(\S+)\s+begin\s*-->\s*$")
END = re.compile(r"^\s*<!--\s*(\S+)\s+end\s*-->\s*$")


def hashes(text):
    """The commit hashes the text names, in order."""
    found = []
    for m in HEX.finditer(text):
        h = m.group(1)
        if re.search(r"[0-9]", h) and re.search(r"[a-f]", h):
            found.append(h)
    for m in AFTER_COMMIT.finditer(text):
        found.append(m.group(1))
    return list(dict.fromkeys(found))


_known = {}


def is_commit(h, use_git):
    """Whether `h` names a commit of the repository (always true without git)."""
    if not use_git:
        return True
    if h not in _known:
        r = subprocess.run(
            ["git", "cat-file", "-e", h + "^{commit}"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        _known[h] = r.returncode == 0
    return _known[h]


def scan(lines):
    """The file's tables as (start, end) line indices, its headings as (index, level), and
    which lines are fenced code."""
    fenced = [False] * len(lines)
    inside = False
    for i, line in enumerate(lines):
        if FENCE.match(line):
            fenced[i] = True
            inside = not inside
            continue
        fenced[i] = inside
    headings = []
    tables = []
    i = 0
    while i < len(lines):
        if fenced[i]:
            i += 1
            continue
        m = HEADING.match(lines[i])
        if m:
            headings.append((i, len(m.group(1))))
        if (
            TABLE_ROW.match(lines[i])
            and i + 1 < len(lines)
            and not fenced[i + 1]
            and DELIMITER.match(lines[i + 1])
        ):
            j = i + 2
            while j < len(lines) and not fenced[j] and TABLE_ROW.match(lines[j]):
                j += 1
            tables.append((i, j))
            i = j
            continue
        i += 1
    return tables, headings, fenced


def is_reference(lines, start):
    """Whether `<!-- not-figures -->` stands just before the table or its caption."""
    k = start - 1
    while k >= 0 and not lines[k].strip():
        k -= 1
    if k >= 0 and lines[k].strip() == NOT_FIGURES:
        return True
    # The caption paragraph directly above: the marker inside it, or just above it.
    while k >= 0 and lines[k].strip():
        if lines[k].strip() == NOT_FIGURES:
            return True
        k -= 1
    while k >= 0 and not lines[k].strip():
        k -= 1
    return k >= 0 and lines[k].strip() == NOT_FIGURES


def caption_of(lines, start, in_table, fenced):
    """The paragraph directly above the table (past blank lines and a `not-figures`
    comment): its consecutive lines of text, up to a blank line, a heading, a table or a
    fence."""
    k = start - 1
    while k >= 0 and (not lines[k].strip() or lines[k].strip() == NOT_FIGURES):
        k -= 1
    caption = []
    while (
        k >= 0
        and lines[k].strip()
        and not in_table[k]
        and not fenced[k]
        and not HEADING.match(lines[k])
    ):
        caption.insert(0, lines[k])
        k -= 1
    return caption


def cells(row):
    """The cells of a table row."""
    row = row.strip()
    if row.startswith("|"):
        row = row[1:]
    if row.endswith("|"):
        row = row[:-1]
    return [c.strip() for c in row.split("|")]


def commit_column(rows, use_git):
    """The commits a table's `commit` column names, when every row names one there."""
    header = [c.lower() for c in cells(rows[0])]
    if "commit" not in header:
        return []
    k = header.index("commit")
    found = []
    for row in rows[2:]:
        c = cells(row)
        named = [h for h in hashes(c[k]) if is_commit(h, use_git)] if k < len(c) else []
        if not named:
            return []
        found += named
    return found


def check_file(path, use_git):
    """The failures of one file, and how many figure and reference tables it has."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    tables, headings, fenced = scan(lines)
    in_table = [False] * len(lines)
    for s, e in tables:
        for k in range(s, e):
            in_table[k] = True
    # The file's stamp: the text before its first heading of level 2 or more and its first
    # table.
    first = next((i for i, lvl in headings if lvl >= 2), len(lines))
    first = min([first] + [s for s, _ in tables])
    preamble = "\n".join(lines[:first])
    stamped = SCRIPT.search(preamble) or re.search(r"\bWritten by\b", preamble)
    stamp = preamble if stamped and hashes(preamble) else ""
    # Marker blocks.
    blocks = []
    open_at = {}
    for i, line in enumerate(lines):
        if fenced[i]:
            continue
        m = BEGIN.match(line)
        if m:
            open_at[m.group(1)] = i
        m = END.match(line)
        if m and m.group(1) in open_at:
            blocks.append((open_at.pop(m.group(1)), i))
    failures = []
    figures = references = 0
    for start, end in tables:
        if is_reference(lines, start):
            references += 1
            continue
        figures += 1
        above = [(i, lvl) for i, lvl in headings if i < start]
        caption = caption_of(lines, start, in_table, fenced)
        caption.append(lines[start])
        # The headings of the sections around it: its own, then each nearest heading of a
        # lower level.
        chain = []
        level = 7
        for i, lvl in reversed(above):
            if lvl < level:
                chain.append(lines[i])
                level = lvl
        block = []
        for b, e in blocks:
            if b < start < e:
                block += [lines[k] for k in range(b, e) if not in_table[k]]
        context = "\n".join(caption + chain + block + [stamp])
        named = hashes(context)
        good = [h for h in named if is_commit(h, use_git)]
        good += commit_column(lines[start:end], use_git)
        if good:
            if VERBOSE:
                print("%s:%d: names %s" % (path, start + 1, ", ".join(good)))
            continue
        header = lines[start].strip()
        if len(header) > 70:
            header = header[:67] + "..."
        scripts = sorted(set(SCRIPT.findall("\n".join(caption + block))))
        why = "names no commit"
        if named:
            why = "names %s, not a commit of this repository" % ", ".join(named)
        rerun = "; rerun %s" % " or ".join(scripts) if scripts else ""
        failures.append("%s:%d: figure table %s %s%s" % (path, start + 1, header, why, rerun))
    return failures, figures, references


def self_test():
    """The rule on made-up documents: which pass and which fail."""
    import tempfile

    head = git_head()
    table = "| a | b |\n|---|---|\n| 1 | 2 |\n"
    cases = [
        ("no commit", "# T\n\nMeasured by scripts/x.sh:\n\n" + table, 1),
        ("commit in the caption", "# T\n\nMeasured at commit %s:\n\n%s" % (head, table), 0),
        ("commit in the heading", "# T\n\n## Run at commit %s\n\n%s" % (head, table), 0),
        ("commit two paragraphs up", "# T\n\nAt commit %s.\n\nThen:\n\n%s" % (head, table), 1),
        ("a reference table", "# T\n\n<!-- not-figures -->\n\n" + table, 0),
        ("a table in a fence", "# T\n\n```\n" + table + "```\n", 0),
        ("not a commit", "# T\n\nAt commit 0123456789abcdef0123:\n\n" + table, 1),
        ("not recorded", "# T\n\n(commit not recorded; rerun scripts/x.sh)\n\n" + table, 1),
    ]
    bad = 0
    with tempfile.TemporaryDirectory() as d:
        for name, text, want in cases:
            path = os.path.join(d, "case.md")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            got = len(check_file(path, head is not None)[0])
            if head is None and name == "not a commit":
                continue
            if got != want:
                print("self-test: %s: %d failures, expected %d" % (name, got, want))
                bad += 1
    print("figure-commits self-test: %d of %d cases as expected" % (len(cases) - bad, len(cases)))
    return 1 if bad else 0


def git_head():
    """HEAD's short hash, or None outside a git repository."""
    r = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    )
    return r.stdout.strip() if r.returncode == 0 else None


def main(argv):
    global VERBOSE
    use_git = True
    files = []
    for a in argv:
        if a == "--no-git":
            use_git = False
        elif a == "--verbose":
            VERBOSE = True
        elif a == "--self-test":
            return self_test()
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            files.append(a)
    if not files:
        root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
        os.chdir(root)
        files = ["README.md"] + sorted(glob.glob("docs/*.md"))
    if use_git:
        r = subprocess.run(
            ["git", "rev-parse", "--git-dir"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        if r.returncode != 0:
            print("figure-commits: not in a git repository; hashes are not resolved")
            use_git = False
    failures = []
    figures = references = 0
    for path in files:
        f, n, r = check_file(path, use_git)
        failures += f
        figures += n
        references += r
    for line in failures:
        print(line)
    ok = figures - len(failures)
    print(
        "figure-commits: %d of %d figure tables name their commit (%d reference tables skipped)"
        % (ok, figures, references)
    )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
