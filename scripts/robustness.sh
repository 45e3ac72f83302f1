#!/usr/bin/env bash
# Repeats every `twopalm verify` figure of docs/RESULTS.md (sections 3 to 7 and 12) and writes
# verify's output, under each command, to docs/robustness-figures.md:
#
#   - the default Figure 3 and Figure 4 plans, seed 1;
#   - the funnel plans of both paper tasks, seeds 1 and 2;
#   - the 9-step TURN plan (tests/plans/figure3_turns.plan.json), rigid and with palm 2 at
#     C = 2 mm per weight, and its perturbations one at a time (examples/robustness.rs);
#   - the robust plan (tests/plans/figure3_robust.plan.json), rigid, C = 2 and C = 2.5, seeds
#     1 and 2;
#   - the table plan (tests/plans/figure3_table.plan.json), rigid and C = 2.5, seeds 1 and 2,
#     and the default table plan;
#   - the squeeze sweep on the default Figure 3 plan, nominal world.
#
# Usage: scripts/robustness.sh   (about an hour on 2 cores once built)
# The committed plans are used as they are; the default and funnel plans are planned first.
set -euo pipefail
cd "$(dirname "$0")/.."

out=docs/robustness-figures.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "building (release) …" >&2
cargo build --release --quiet --bin twopalm --example robustness
# Where cargo builds: CARGO_TARGET_DIR when it is set, as cargo itself reads it.
target_dir=${CARGO_TARGET_DIR:-target}
twopalm=$target_dir/release/twopalm
robustness=$target_dir/release/examples/robustness

{
    echo "# Robustness figures"
    echo
    echo "Written by \`scripts/robustness.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), commit"
    echo "$(git rev-parse --short HEAD), on $(uname -sm), $(nproc) cores. Release build."
    echo "The analysis is in [RESULTS.md](RESULTS.md) and [ROBUSTNESS.md](ROBUSTNESS.md)."
    echo
} > "$out"

shown="s|$twopalm|twopalm|; s|$robustness|cargo run --release --example robustness --|"
keep=0
# shellcheck source=scripts/figures-lib.sh
source scripts/figures-lib.sh

# verify ARGS...: `twopalm verify`, its JSON report kept out of the tree.
verify() { run "$twopalm" verify "$@" --report "$work/verify.json"; }

section() { printf '## %s\n\n' "$1" >> "$out"; }

section "Default plans"
run "$twopalm" plan fixtures/figure3.json -o "$work/figure3.plan.json"
verify "$work/figure3.plan.json" --trials 100 --seed 1
run "$twopalm" plan fixtures/figure4.json -o "$work/figure4.plan.json"
verify "$work/figure4.plan.json" --trials 100 --seed 1

section "Squeeze, default Figure 3 plan"
for s in 0 0.001 0.005 0.02 0.1 0.3; do
    verify "$work/figure3.plan.json" --trials 1 --squeeze-mm "$s"
done

section "Funnel plans"
for task in figure3 figure4; do
    run "$twopalm" funnel "fixtures/$task.json" -o "$work/$task.funnel.plan.json"
    for seed in 1 2; do
        verify "$work/$task.funnel.plan.json" --trials 100 --seed "$seed"
    done
done

section "TURN plan (9 steps)"
plan=tests/plans/figure3_turns.plan.json
verify "$plan" --trials 100 --seed 1
verify "$plan" --trials 100 --seed 1 --palm2-compliance-mm-per-weight 2
run "$robustness" "$plan" --trials 40 --scales 0.25,0.5,1

section "Robust plan (12 steps)"
plan=tests/plans/figure3_robust.plan.json
verify "$plan" --trials 100 --seed 1
for c in 2 2.5; do
    for seed in 1 2; do
        verify "$plan" --trials 100 --seed "$seed" --palm2-compliance-mm-per-weight "$c"
    done
done

section "Picked up off a table"
plan=tests/plans/figure3_table.plan.json
verify "$plan" --trials 100 --seed 1
for seed in 1 2; do
    verify "$plan" --trials 100 --seed "$seed" --palm2-compliance-mm-per-weight 2.5
done
run "$twopalm" plan fixtures/figure3_table.json -o "$work/figure3-table.plan.json"
verify "$work/figure3-table.plan.json" --trials 100 --seed 1

echo "wrote $out" >&2
