#!/usr/bin/env bash
# Mutation testing of the modules that decide labels and certificates: runs cargo-mutants
# (configured by .cargo/mutants.toml) on a named file set and writes that set's section of
# docs/MUTANTS.md: the command, the commit, the machine, the counts, and every mutant the
# tests miss, each with the reason recorded for it in scripts/mutants-why.tsv ("not
# explained" when there is none). A later run of the same set replaces its section; a run
# of another set adds one. The summary at the top lists every section's counts.
#
# Usage: scripts/mutants.sh [FILE ...]   (default: the file set below)
#   JOBS=N   parallel build/test jobs (default 2)
#   OUT=FILE where the report goes (default docs/MUTANTS.md)
#   REASONS=1 only rewrite the reasons of the missed mutants already in the report from
#            scripts/mutants-why.tsv, running nothing: a reason is an explanation, not a
#            measurement, and may be written after the run
# Needs cargo-mutants: cargo install cargo-mutants --locked
# Not part of .ci/run: it rebuilds the library once per mutant.
set -euo pipefail
cd "$(dirname "$0")/.."

# The default set fits in 30 minutes on 2 cores: each mutant rebuilds the library, the command
# line and the test crates of .cargo/mutants.toml. Measured with six of them (docs/MUTANTS.md,
# before tests/flush_regrip.rs joined): 16 mutants in 843 s, a 4-minute first build and then
# about 40 s a mutant, two at a time; an earlier run took 65 s a mutant.
# It is the exact sign of a boundary polynomial at a configuration, which decides every cut
# of a motion's certificate and every slice's curves, and the friction cone's edges. Name
# other files to run them instead; src/mechanics/label.rs (70 mutants) alone takes longer.
files=("$@")
if [[ ${#files[@]} -eq 0 ]]; then
    files=(src/mechanics/boundary_poly.rs src/mechanics/cone.rs)
fi
jobs=${JOBS:-2}
out=${OUT:-docs/MUTANTS.md}
why=scripts/mutants-why.tsv

# The reasons file keys mutants by file, function and replacement, without line and column,
# so that an edit elsewhere in the file does not orphan a reason.
reason_of() {
    local key
    key=$(sed -E 's/^([^:]+):[0-9]+:[0-9]+: /\1: /' <<< "$1")
    awk -F'\t' -v k="$key" '$1 == k { print $2; exit }' "$why" 2>/dev/null || true
}
missed_row() {
    local reason
    reason=$(reason_of "$1")
    printf '| `%s` | %s |\n' "$(sed 's/|/\\|/g' <<< "$1")" "${reason:-not explained}"
}
if [[ -n "${REASONS:-}" ]]; then
    [[ -f "$out" ]] || { echo "no report at $out" >&2; exit 2; }
    tmp=$(mktemp)
    while IFS= read -r line; do
        if [[ "$line" =~ ^\|\ \`(src/[^\`]+)\`\ \| ]]; then
            # The report escapes the table's bars (`||`); the reasons file does not.
            missed_row "$(sed 's/\\|/|/g' <<< "${BASH_REMATCH[1]}")"
        else
            printf '%s\n' "$line"
        fi
    done < "$out" > "$tmp"
    mv "$tmp" "$out"
    echo "rewrote the reasons in $out" >&2
    exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

command -v cargo-mutants > /dev/null || {
    echo "cargo-mutants is not installed: cargo install cargo-mutants --locked" >&2
    exit 2
}
args=()
for f in "${files[@]}"; do args+=(-f "$f"); done
# The library's unit tests are the algebra's (.cargo/mutants.toml leaves them out otherwise).
if printf '%s\n' "${files[@]}" | grep -q '^src/algebra/'; then
    args+=(--cargo-arg=--lib)
fi
commit=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain --untracked-files=no | grep -q . && echo ", with uncommitted changes" || true)
start=$(date +%s)
rc=0
cargo mutants "${args[@]}" -j "$jobs" -o "$work" 2>&1 | tee "$work/log.txt" >&2 || rc=$?
seconds=$(( $(date +%s) - start ))
# cargo-mutants exits 2 when some mutants are missed and 3 when some time out: results.
if [[ $rc -ne 0 && $rc -ne 2 && $rc -ne 3 ]]; then
    echo "cargo mutants failed (exit $rc)" >&2
    exit "$rc"
fi

results=$work/mutants.out
count() { if [[ -f "$results/$1" ]]; then grep -c . "$results/$1" || true; else echo 0; fi; }
caught=$(count caught.txt)
missed=$(count missed.txt)
timeout=$(count timeout.txt)
unviable=$(count unviable.txt)
viable=$(( caught + missed + timeout ))
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ //' || true)
pct() { awk -v c="$1" -v t="$2" -v v="$3" 'BEGIN { if (v == 0) print "–"; else printf "%.1f", 100 * (c + t) / v }'; }
key="${files[*]}"
# This run's section. Its first line names the file set, so that a later run of the same set
# replaces it and a run of another set is added beside it; its table row (the only line that
# starts with "| src/") feeds the summary.
section=$work/section.md
{
    echo "<!-- mutants: $key -->"
    # The heading names the commit, so that every table of the section (the counts and the
    # missed mutants) names the commit it was measured on.
    echo "## $key (commit $commit)"
    echo
    echo "Run on $(date -u +%Y-%m-%dT%H:%MZ), commit $commit$dirty, on $(uname -sm), $(nproc) cores${cpu:+ ($cpu)}."
    echo
    echo "- command: \`cargo mutants ${args[*]} -j $jobs\` ($(cargo mutants --version))"
    echo "- wall time: $seconds s"
    echo
    echo "| files | commit | viable | caught | missed | timed out | unviable | caught, % |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|"
    echo "| $key | $commit | $viable | $caught | $missed | $timeout | $unviable | $(pct "$caught" "$timeout" "$viable") |"
    echo
    if [[ $missed -eq 0 ]]; then
        echo "Missed mutants: none."
    else
        echo "Missed mutants, each with the reason recorded in \`$why\`: why the mutant is"
        echo "equivalent (no input can tell it from the original), or why it stays."
        echo
        echo "| mutant | why it survives |"
        echo "|---|---|"
        while IFS= read -r m; do
            missed_row "$m"
        done < "$results/missed.txt"
    fi
    echo "<!-- /mutants -->"
} > "$section"

# The sections already in the report, each in its own file, in their order; this run's
# replaces the one of the same file set, or comes last.
sections=$work/sections
mkdir -p "$sections"
if [[ -f "$out" ]]; then
    awk -v dir="$sections" '
        /^<!-- mutants: / { n++; f = sprintf("%s/%03d.md", dir, n) }
        f { print > f }
        /^<!-- \/mutants -->/ { close(f); f = "" }
    ' "$out"
fi
placed=
for f in "$sections"/*.md; do
    [[ -e "$f" ]] || continue
    if [[ "$(head -1 "$f")" == "<!-- mutants: $key -->" ]]; then
        cp "$section" "$f"
        placed=1
    fi
done
[[ -n "$placed" ]] || cp "$section" "$sections/999.md"

rows=$(cat "$sections"/*.md | grep '^| src/')
{
    echo "# Mutation testing"
    echo
    echo "Written by \`scripts/mutants.sh\`, one section per file set it was run on; re-run the"
    echo "script rather than edit this file. cargo-mutants changes one operator, one return value"
    echo "or one match arm of the library at a time, rebuilds, and runs the tests that"
    echo ".cargo/mutants.toml names; a mutant is *caught* when a test fails, *missed* when all"
    echo "pass, *unviable* when it does not compile (not counted). Functions that only make text"
    echo "for people (\`fmt\`, \`name\`, \`symbol\`, \`digit\`, \`meaning\`) are excluded there. A mutant that"
    echo "times out (the tests run past cargo-mutants' limit) is counted as caught: the change"
    echo "made the tests loop or slow down beyond reason."
    echo
    echo "## Summary"
    echo
    echo "Each row is a section below, run on the commit it names."
    echo
    echo "| files | commit | viable | caught | missed | timed out | unviable | caught, % |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|"
    echo "$rows"
    echo
    # The total is a sentence, not a row: its rows come from several commits.
    awk -F'|' '{ v += $4; c += $5; m += $6; t += $7; u += $8 }
        END { printf "In all: %d viable mutants, %d caught, %d missed, %d timed out (%s%% caught or timed out), %d unviable.\n",
              v, c, m, t, v == 0 ? "–" : sprintf("%.1f", 100 * (c + t) / v), u }' <<< "$rows"
    for f in "$sections"/*.md; do
        echo
        cat "$f"
    done
} > "$out"
echo "wrote $out: $caught caught, $missed missed, $timeout timed out, $unviable unviable in $seconds s" >&2
