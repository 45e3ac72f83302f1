#!/usr/bin/env bash
# Plans the benchmark corpus (fixtures/corpus/tasks.jsonl, written by scripts/corpus.py) with
# `twopalm batch` in a release build, executes each plan in perturbed worlds, and writes the
# coverage table, with the command, the commit, the date and the machine, to
# docs/COVERAGE.md, and why the tasks whose search certified no motion got none
# (scripts/refusals.py).
#
# Usage: scripts/coverage.sh
#   VERIFY=N     trials per plan (`batch --verify N`; default 20; 0 executes nothing)
#   SHARD=K/N    plan only every N-th task from the K-th (`batch --shard K/N`): a documented
#                subset when the whole corpus takes too long (default 1/1, every task)
#   BATCH_ARGS   further planner flags for `twopalm batch`, e.g. "--turns" (default none)
#   OUT=FILE     where the table goes (default docs/COVERAGE.md)
set -euo pipefail
cd "$(dirname "$0")/.."

verify=${VERIFY:-20}
shard=${SHARD:-1/1}
extra=${BATCH_ARGS:-}
out=${OUT:-docs/COVERAGE.md}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "building (release, a few minutes) …" >&2
cargo build --release --quiet --bin twopalm
twopalm=${CARGO_TARGET_DIR:-target}/release/twopalm

command="twopalm batch fixtures/corpus/tasks.jsonl -o results.jsonl --verify $verify --shard $shard${extra:+ $extra}"
echo "$command" >&2
start=$(date +%s)
# shellcheck disable=SC2086 # BATCH_ARGS is a list of flags
"$twopalm" batch fixtures/corpus/tasks.jsonl -o "$work/results.jsonl" --verify "$verify" \
    --shard "$shard" $extra 2> "$work/summary.txt"
seconds=$(( $(date +%s) - start ))
cat "$work/summary.txt" >&2
results=$work/results.jsonl
[[ "$shard" == 1/1 ]] || results=$(ls "$work"/results.*-of-*.jsonl)

cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ //' || true)
# The history: every earlier run's overall row, kept from the table being replaced.
history=$work/history.md
python3 - "$out" > "$history" <<'PY'
import re, sys
try:
    text = open(sys.argv[1]).read()
except FileNotFoundError:
    sys.exit()
rows = re.findall(r"^\| [0-9a-f]{7,} .*\|$", text.split("## History", 1)[-1], re.M) if "## History" in text else []
commit = re.search(r"^- commit: (\S+)", text, re.M)
date = re.search(r"^- date: (.+)$", text, re.M)
total = re.search(r"^\| \*\*all\*\* \|(.*)$", text, re.M)
if commit and date and total and not any(r.startswith(f"| {commit[1]} ") for r in rows):
    rows.append(f"| {commit[1]} | {date[1]} |{total[1]}")
# Rows from before the funnel plans had a column (14 cells) get "–" in it.
def widened(row):
    cells = row.strip("|").split("|")
    if len(cells) == 14:
        cells.insert(4, " – ")
    return "|" + "|".join(cells) + "|"
print("\n".join(widened(r) for r in rows))
PY
{
    echo "# Coverage of the benchmark corpus"
    echo
    echo "What the planner does with the tasks of \`fixtures/corpus/tasks.jsonl\` (written by"
    echo "\`scripts/corpus.py\`), measured by \`scripts/coverage.sh\`; run it again to measure"
    echo "again. The batch plans each task as \`twopalm plan\` does with the same flags: by"
    echo "default a funnel plan first, kept only when it ends on the goal edge in both engines"
    echo "nominally and in all of its 20 judging runs, else the certified search; \"funnel"
    echo "plans\" counts the funnel's. A family is a task name's parts before its first number. \"No plan\" is split"
    echo "by the result line's \`no_plan_class\`: the search explored everything its motions"
    echo "reach (search exhausted), a budget stopped it (budget hit), the start edge is longer"
    echo "than palm 1 holds flush (edge over palm), no palm 2 angle catches the part after the"
    echo "TILT (no catch), the TILT tips the part over instead of sliding it onto palm 2 (tilt"
    echo "tips). With \`--verify N\` each checked plan ran in N perturbed worlds in each"
    echo "engine (rapier2d-f64 and Box2D v3, \`twopalm verify\`'s default perturbations, seed"
    echo "1); a plan executes well with at least 95% of them succeeding in each engine, and"
    echo "\"trials succeeded\" sums both engines' trials."
    echo
    echo "- command: \`$command\` (default planner options otherwise)"
    if [[ "$shard" != 1/1 ]]; then
        echo "- **a subset**: shard $shard of the corpus, every ${shard#*/}-th task; the whole"
        echo "  corpus: \`VERIFY=$verify scripts/coverage.sh\`"
    fi
    echo "- commit: $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src Cargo.toml Cargo.lock fixtures/corpus || echo ' (with uncommitted changes)')"
    echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "- machine: $(uname -sm), $(nproc) cores${cpu:+, $cpu}"
    echo "- wall time: $seconds s; the batch's summary: $(sed 's/^[^:]*: //' "$work/summary.txt" | tail -1)"
    echo
    # shellcheck disable=SC2086 # one file, or a shard's files
    python3 scripts/coverage.py $results
    echo
    # shellcheck disable=SC2086 # one file, or a shard's files
    python3 scripts/refusals.py "$twopalm" fixtures/corpus/tasks.jsonl $results
    echo
    echo "## History"
    echo
    echo "The overall row of every earlier run of this script, oldest first, as each wrote it"
    echo "(the table above is the latest). Kept by \`scripts/coverage.sh\` from the file it replaces."
    echo "Rows before the funnel plans had a column ran the certified search alone and executed"
    echo "each plan in rapier2d-f64 alone."
    echo
    echo "| commit | date | tasks | plans | funnel plans | search exhausted | budget hit | edge over palm | no catch | tilt tips | other no plan | invalid | plans executed | ≥ 95% success | trials succeeded |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    cat "$history"
} > "$out"
echo "wrote $out" >&2
