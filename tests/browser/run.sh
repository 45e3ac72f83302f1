#!/usr/bin/env bash
# The HTML plan viewer in a real browser: headless Debian chromium, driven by playwright-core
# (pinned in package-lock.json). Installs chromium with apt-get when it is missing (CI runs as
# root). Usage: tests/browser/run.sh [VIEWER.html PLAN.json]; without arguments it plans the
# Figure 3 task into target/browser/ first. The screenshots go to target/browser/viewer.png and
# viewer-simulated.png (the plan with `animate --simulate`).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/target/browser"
mkdir -p "$out"
if [ $# -ge 2 ]; then
    html="$(realpath "$1")"
    plan="$(realpath "$2")"
else
    (cd "$root" && cargo run --quiet -- plan -o "$out/figure3.plan.json" \
        --svg "$out/figure3.filmstrip.svg" >/dev/null)
    html="$out/figure3.html"
    plan="$out/figure3.plan.json"
fi
if ! command -v chromium >/dev/null 2>&1; then
    echo "installing chromium (Debian) with apt-get"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
(cd "$here" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
node "$here/viewer.test.mjs" "$html" "$plan" "$out/viewer.png"
# The same plan with the engine's part beside the planned one.
(cd "$root" && cargo run --quiet -- animate "$plan" -o "$out/simulated.html" \
    --simulate >/dev/null)
node "$here/viewer.test.mjs" "$out/simulated.html" "$plan" "$out/viewer-simulated.png"
