#!/usr/bin/env bash
# Repeats the figures of docs/RESULTS.md that are not `twopalm verify` runs (those are
# scripts/robustness.sh's) and writes each command's output, with its wall-clock time, to
# docs/results-figures.md:
#
#   - the paper's figures (`twopalm figures`, section 2), written to a scratch folder;
#   - planning times of the TURN, robust and table plans (sections 5 to 7);
#   - the grasp table (`examples/grasps.rs`, section 4);
#   - the planner with the engine in its loop, `--simulate dynamic|all`, `--unambiguous`,
#     and `--kernel f64` (section 8);
#   - the Zebra and four-DOF plans and their compilation (section 9);
#   - the engine tests and the Figure 6 sweep (sections 10 and 11);
#   - the engine bench (section 12).
#
# Usage: scripts/results.sh   (well over an hour on 2 cores once built: the TURN searches
# and `--simulate all` take minutes each)
set -euo pipefail
cd "$(dirname "$0")/.."

out=docs/results-figures.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "building (release) …" >&2
cargo build --release --quiet --bin twopalm --example grasps --example figure6
# Where cargo builds: CARGO_TARGET_DIR when it is set, as cargo itself reads it.
target_dir=${CARGO_TARGET_DIR:-target}
twopalm=$target_dir/release/twopalm

{
    echo "# Results figures"
    echo
    echo "Written by \`scripts/results.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), commit"
    echo "$(git rev-parse --short HEAD), on $(uname -sm), $(nproc) cores. Release build."
    echo "The analysis is in [RESULTS.md](RESULTS.md)."
    echo
} > "$out"

shown="s|$twopalm|twopalm|; s|$target_dir/|target/|g; s|$work/|./|g"
keep=200
# shellcheck source=scripts/figures-lib.sh
source scripts/figures-lib.sh

section() { printf '## %s\n\n' "$1" >> "$out"; }

section "2. The paper's figures"
run "$twopalm" figures --out "$work/figures"

section "4. Which grasps hold"
run $target_dir/release/examples/grasps fixtures/figure3.json

section "5–7. Planning times"
turn_margins=(--turn-margin-deg 5 --turn-friction-factor 1.1 --slide-friction-factor 1.2)
run "$twopalm" plan fixtures/figure3.json --turns --unambiguous -o "$work/f3-turns.plan.json"
run "$twopalm" plan fixtures/figure4.json --turns --unambiguous -o "$work/f4-turns.plan.json"
run "$twopalm" plan fixtures/figure3.json --turns --unambiguous "${turn_margins[@]}" -o "$work/f3-robust.plan.json"
run "$twopalm" plan fixtures/figure3_table.json --turns --unambiguous "${turn_margins[@]}" -o "$work/f3-table.plan.json"
cmp "$work/f3-turns.plan.json" tests/plans/figure3_turns.plan.json >> "$out" 2>&1 || true
cmp "$work/f3-robust.plan.json" tests/plans/figure3_robust.plan.json >> "$out" 2>&1 || true
cmp "$work/f3-table.plan.json" tests/plans/figure3_table.plan.json >> "$out" 2>&1 || true

section "8. The planner with the engine in its loop"
run "$twopalm" -v plan fixtures/figure3.json -o "$work/f3.plan.json"
run "$twopalm" -v plan fixtures/figure4.json -o "$work/f4.plan.json"
run "$twopalm" -v plan fixtures/figure4.json --simulate all --slice-spacing-deg 5 -o "$work/x.plan.json"
run "$twopalm" -v plan fixtures/figure4.json --simulate all --slice-spacing-deg 5 --unambiguous -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure3.json --simulate all -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure3.json --unambiguous -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure4.json --unambiguous -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure3.json --kernel f64 -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure4.json --kernel f64 -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure3.json --paper-workspace -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure4.json --paper-workspace -o "$work/x.plan.json"

section "9. The Zebra cell and the four-DOF device"
fig4_window=(--angle-grain-deg 20 --phi-range-deg -60,240,30,330 --max-expansions 40000)
run "$twopalm" plan fixtures/figure3.json --device zebra --simulate none -o "$work/z3.plan.json"
run "$twopalm" zebra "$work/z3.plan.json" --csv "$work/z3.csv"
run "$twopalm" plan fixtures/figure4.json --device zebra --simulate none "${fig4_window[@]}" -o "$work/z4.plan.json"
run "$twopalm" zebra "$work/z4.plan.json" --csv "$work/z4.csv"
run "$twopalm" plan fixtures/figure4.json --device zebra "${fig4_window[@]}" -o "$work/x.plan.json"
run "$twopalm" zebra "$work/f3.plan.json"
run "$twopalm" zebra "$work/f4.plan.json"
run "$twopalm" zebra "$work/f3.plan.json" --device 4dof
run "$twopalm" zebra "$work/f4.plan.json" --device 4dof
run "$twopalm" plan fixtures/figure3.json --device 4dof -o "$work/x.plan.json"
run "$twopalm" plan fixtures/figure4.json --device 4dof -o "$work/x.plan.json"
run cargo test --release --quiet --test zebra -- --nocapture

section "10. The engine against the analytic results"
run cargo test --release --quiet --test sim --test sim_section5 --test pickup -- --nocapture

section "11. Figure 6"
run $target_dir/release/examples/figure6

section "12. Execution speed"
run cargo bench --quiet --bench sim

echo "wrote $out" >&2
