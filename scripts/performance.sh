#!/usr/bin/env bash
# Measures every figure docs/PERFORMANCE.md discusses, on this machine, now, and writes them
# with the commands that measured them and the machine they ran on to
# docs/performance-figures.md (the analysis stays in docs/PERFORMANCE.md):
#
#   - the criterion benches against their targets (the Figure 20 slice, the region graphs
#     and the plans of both paper tasks, each kernel, and `twopalm plan`'s default plan of
#     each, a funnel judged in both engines), medians over ROUNDS runs;
#   - scaling with the number of vertices (`examples/scaling.rs`);
#   - the exact planner against its f64 twin and the grid baseline (`twopalm compare` on the
#     paper tasks and 50 generated ones);
#   - batch throughput (`twopalm batch` over 1000 generated tasks, every core).
#
# Usage: scripts/performance.sh [ROUNDS]   (default 3; 15 minutes on 2 cores once built)
#        QUICK=1 scripts/performance.sh    (one round, 10 and 100 generated tasks, the
#                                           scaling example's graphs up to n = 6: a check
#                                           that the script runs, not figures to quote)
#
# The benches share the machine with nothing else only if you let them: stop other work
# first, and compare ratios within one run rather than absolute times across runs.
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=${1:-3}
compare_count=50
batch_count=1000
graph_n=12
if [[ -n "${QUICK:-}" ]]; then
    rounds=1 compare_count=10 batch_count=100 graph_n=6
fi
out=docs/performance-figures.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "building (release: one codegen unit and LTO, a few minutes) …" >&2
cargo build --release --quiet --bin twopalm --example scaling
cargo bench --quiet --no-run --bench arrangement --bench region_graph --bench plan 2>/dev/null
# Where cargo builds: CARGO_TARGET_DIR when it is set, as cargo itself reads it.
target_dir=${CARGO_TARGET_DIR:-target}
twopalm=$target_dir/release/twopalm

# The median of criterion's median estimate for bench directory $1 over the rounds so far,
# in ms, from the numbers collected in $work/$1.
median_ms() {
    sort -g "$work/$1" | awk '{v[NR] = $1} END {printf "%.3g", v[int((NR + 1) / 2)] / 1e6}'
}
rounds_ms() {
    awk '{printf "%s%.3g", (NR > 1 ? ", " : ""), $1 / 1e6}' "$work/$1"
}
# criterion's median estimate of bench directory $1 after its last run, appended to $work/$1.
collect() {
    local f="$target_dir/criterion/$1/new/estimates.json"
    grep -oE '"median":\{"confidence_interval":\{[^}]*\},"point_estimate":[0-9.eE+-]+' "$f" |
        sed -E 's/.*"point_estimate"://' >> "$work/$1"
}

# Each row: bench file, criterion filter, criterion directory, target in ms (or "–").
benches=(
    "arrangement|figure 20 slice \\(block, θ = 20°\\)\$|decompose_figure 20 slice (block, θ = 20°)|2"
    "region_graph|^region graph/figure3\$|region graph_figure3|100"
    "region_graph|^region graph/figure4\$|region graph_figure4|250"
    "plan|^plan/figure3\$|plan_figure3|200"
    "plan|^plan/figure4\$|plan_figure4|500"
    "plan|^plan/figure3/default\$|plan_figure3_default|1000"
    "plan|^plan/figure4/default\$|plan_figure4_default|2000"
    "region_graph|^region graph/figure3/f64\$|region graph_figure3_f64|–"
    "region_graph|^region graph/figure4/f64\$|region graph_figure4_f64|–"
    "plan|^plan/figure3/f64\$|plan_figure3_f64|–"
    "plan|^plan/figure4/f64\$|plan_figure4_f64|–"
)
load_start=$(cut -d' ' -f1 /proc/loadavg)
for r in $(seq "$rounds"); do
    for row in "${benches[@]}"; do
        IFS='|' read -r file filter dir _ <<< "$row"
        echo "round $r/$rounds: $dir …" >&2
        cargo bench --quiet --bench "$file" -- "$filter" > /dev/null 2>&1
        collect "$dir"
    done
done
load_benches=$(cut -d' ' -f1 /proc/loadavg)

echo "scaling …" >&2
scaling_started=$(date +%s)
scaling=$($target_dir/release/examples/scaling "$graph_n")
scaling_s=$(( $(date +%s) - scaling_started ))

echo "compare on the paper tasks and $compare_count generated ones …" >&2
"$twopalm" generate --count "$compare_count" --seed 1 -o "$work/compare.jsonl"
compare_started=$(date +%s)
compare=$("$twopalm" compare fixtures/figure3.json fixtures/figure4.json "$work/compare.jsonl")
compare_s=$(( $(date +%s) - compare_started ))

echo "batch over $batch_count generated tasks …" >&2
"$twopalm" generate --count "$batch_count" --seed 1 -o "$work/batch.jsonl"
batch=$("$twopalm" batch "$work/batch.jsonl" -o "$work/results.jsonl" --strategy search 2>&1 | tail -n 1)
load_end=$(cut -d' ' -f1 /proc/loadavg)

{
    echo "# Performance figures"
    echo
    echo "Written by \`scripts/performance.sh${1:+ $1}\`${QUICK:+ with QUICK=1 (a check of the script: not figures to quote)}; what they mean is in"
    echo "\`docs/PERFORMANCE.md\`. Re-run the script rather than edit this file."
    echo
    echo "- commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src benches examples Cargo.toml || echo ', with uncommitted changes'), $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "- $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)"
    echo "- load average $load_start before the benches, $load_benches after them, $load_end at the end"
    echo
    echo "## The benches against their targets"
    echo
    echo "\`cargo bench --bench FILE -- FILTER\`, single thread, the exact kernel unless the id"
    echo "ends \`/f64\`, except \`…_default\`, which runs the physics engines on every core;"
    echo "criterion's median, then the median over $rounds round(s), run in turn."
    echo
    echo "| bench | median, ms | target, ms | rounds, ms |"
    echo "|---|---|---|---|"
    for row in "${benches[@]}"; do
        IFS='|' read -r _ _ dir target <<< "$row"
        echo "| $dir | **$(median_ms "$dir")** | $target | $(rounds_ms "$dir") |"
    done
    echo
    echo "## Scaling with the number of vertices"
    echo
    echo "\`target/release/examples/scaling $graph_n\` ($scaling_s s):"
    echo
    echo '```'
    echo "$scaling"
    echo '```'
    echo
    echo "## Exact against numeric planners"
    echo
    echo "\`twopalm generate --count $compare_count --seed 1 -o tasks.jsonl\`, then"
    echo "\`twopalm compare fixtures/figure3.json fixtures/figure4.json tasks.jsonl\` ($compare_s s):"
    echo
    echo "$compare"
    echo
    echo "## Batch planning"
    echo
    echo "\`twopalm generate --count $batch_count --seed 1 -o tasks.jsonl\`, then"
    echo "\`twopalm batch tasks.jsonl -o results.jsonl --strategy search\` (the certified search's"
    echo "throughput; one thread per core):"
    echo
    echo "    ${batch#"$work/"}"
} > "$out"
echo "wrote $out" >&2
