#!/usr/bin/env bash
# Mutation testing of the modules that decide labels and certificates: runs cargo-mutants
# (configured by .cargo/mutants.toml) on a named file set and writes docs/MUTANTS.md: the
# command, the commit, the machine, the counts, and every mutant the tests miss, each with
# the reason recorded for it in scripts/mutants-why.tsv ("not explained" when there is none).
#
# Usage: scripts/mutants.sh [FILE ...]   (default: the file set below)
#   JOBS=N   parallel build/test jobs (default 2)
#   OUT=FILE where the report goes (default docs/MUTANTS.md)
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
{
    echo "# Mutation testing"
    echo
    echo "Written by \`scripts/mutants.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), commit"
    echo "$commit$dirty, on $(uname -sm), $(nproc) cores${cpu:+ ($cpu)}; re-run the script rather than"
    echo "edit this file. cargo-mutants changes one operator, one return value or one match arm of"
    echo "the library at a time, rebuilds, and runs the tests that .cargo/mutants.toml names; a"
    echo "mutant is *caught* when a test fails, *missed* when all pass, *unviable* when it does not"
    echo "compile (not counted). Functions that only make text for people (\`fmt\`, \`name\`,"
    echo "\`symbol\`, \`digit\`) are excluded there."
    echo
    echo "- command: \`cargo mutants ${args[*]} -j $jobs\` ($(cargo mutants --version))"
    echo "- wall time: $seconds s"
    echo
    echo "| files | viable | caught | missed | timed out | unviable | caught, % |"
    echo "|---|---:|---:|---:|---:|---:|---:|"
    pct=$(awk -v c="$caught" -v t="$timeout" -v v="$viable" \
        'BEGIN { if (v == 0) print "–"; else printf "%.1f", 100 * (c + t) / v }')
    echo "| ${files[*]} | $viable | $caught | $missed | $timeout | $unviable | $pct |"
    echo
    echo "A mutant that times out (the tests run past cargo-mutants' limit) is counted as caught:"
    echo "the change made the tests loop or slow down beyond reason."
    echo
    echo "## Missed mutants"
    echo
    if [[ $missed -eq 0 ]]; then
        echo "None."
    else
        echo "Each with the reason recorded in \`$why\`: why the mutant is equivalent (no input can"
        echo "tell it from the original), or why it stays."
        echo
        echo "| mutant | why it survives |"
        echo "|---|---|"
        while IFS= read -r m; do
            # The reasons file keys mutants by file, function and replacement, without line
            # and column, so that an edit elsewhere in the file does not orphan a reason.
            key=$(sed -E 's/^([^:]+):[0-9]+:[0-9]+: /\1: /' <<< "$m")
            reason=$(awk -F'\t' -v k="$key" '$1 == k { print $2; exit }' "$why" 2>/dev/null || true)
            printf '| `%s` | %s |\n' "$(sed 's/|/\\|/g' <<< "$m")" "${reason:-not explained}"
        done < "$results/missed.txt"
    fi
} > "$out"
echo "wrote $out: $caught caught, $missed missed, $timeout timed out, $unviable unviable in $seconds s" >&2
