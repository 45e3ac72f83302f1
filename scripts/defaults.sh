#!/usr/bin/env bash
# Measures `twopalm plan`'s default plan for both paper tasks, as a user types it, against the
# certified search's plan (`--strategy search`, the default before the funnel came first), in
# both engines: `twopalm verify --trials 100 --seed 1` at the default perturbations. Writes the
# table, with the commit, between the "defaults.sh" markers of docs/ROBUSTNESS.md.
#
# Also the default plan for each of the paper's devices (`--device zebra`, `--device 4dof`), or
# why there is none.
#
# Usage: scripts/defaults.sh   (about 12 minutes on 2 cores once built)
set -euo pipefail
cd "$(dirname "$0")/.."

doc=docs/ROBUSTNESS.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "building (release) …" >&2
cargo build --release --quiet --bin twopalm
twopalm=${CARGO_TARGET_DIR:-target}/release/twopalm
commit=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain --untracked-files=no | grep -q . && echo ", with uncommitted changes" || true)

rows=()
for task in figure3 figure4; do
    # The default, the certified search alone, and the default for each of the paper's devices.
    for flags in "--strategy auto" "--strategy search" "--device zebra" "--device 4dof"; do
        case "$flags" in
            "--strategy auto") label=auto ;;
            "--strategy search") label=search ;;
            *) label="auto, ${flags}" ;;
        esac
        name=$(echo "$label" | tr -c 'a-z0-9\n' '-')
        plan="$work/$task-$name.plan.json"
        echo "+ twopalm plan fixtures/$task.json $flags" >&2
        start=$(date +%s.%N)
        status=0
        # shellcheck disable=SC2086 # the flags are words
        "$twopalm" plan "fixtures/$task.json" $flags -o "$plan" \
            --svg "$work/x.svg" --html "$work/x.html" > "$work/plan.txt" 2>&1 || status=$?
        end=$(date +%s.%N)
        took=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
        if [ "$status" -ne 0 ]; then
            why=$(grep '^error: ' "$work/plan.txt" | tail -n 1 | sed 's/^error: //; s/|/\\|/g')
            rows+=("| $task | $label | no plan (exit $status): $why | $took s | | | | | |")
            continue
        fi
        echo "+ twopalm verify $plan --trials 100 --seed 1" >&2
        "$twopalm" verify "$plan" --trials 100 --seed 1 --report "$work/report.json" \
            > "$work/verify.txt" 2>&1 || true
        rows+=("$(python3 scripts/defaults_row.py "$work/report.json" "$plan" "$task" "$label" "$took")")
    done
done

table=$(
    echo "<!-- defaults.sh begin -->"
    echo "Written by \`scripts/defaults.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), commit $commit$dirty,"
    echo "on $(uname -sm), $(nproc) cores, release build. Each plan is \`twopalm plan fixtures/TASK.json"
    echo "--strategy S\` (\`auto\` is the default) or, for a device, \`twopalm plan fixtures/TASK.json --device D\`"
    echo "(the default strategy), each figure \`twopalm verify PLAN --trials 100 --seed 1\`"
    echo "at the default perturbations (palm position σ 0.5 mm, palm angle σ 0.5°, friction ± 5%,"
    echo "centre of mass σ 0.3 mm), palm 2 driven as each step's controller in the plan says. The"
    echo "interval is Wilson's 95% interval. The step-end error is the nominal run's largest distance"
    echo "and angle from the plan's pose at a step's end."
    echo
    echo "| task | strategy | plan | planning | engine | nominal | largest step-end error | trials succeeded | 95% interval |"
    echo "|---|---|---|---:|---|---|---|---:|---|"
    printf '%s\n' "${rows[@]}"
    echo "<!-- defaults.sh end -->"
)
python3 - "$doc" "$table" <<'EOF'
import re, sys
path, table = sys.argv[1], sys.argv[2]
text = open(path).read()
pattern = re.compile(r"<!-- defaults.sh begin -->.*?<!-- defaults.sh end -->", re.S)
if not pattern.search(text):
    sys.exit(f"{path} has no defaults.sh markers")
open(path, "w").write(pattern.sub(lambda _: table, text))
EOF
echo "wrote the table in $doc" >&2
