# Shared by the scripts that regenerate the docs' figures (scripts/results.sh,
# scripts/robustness.sh); sourced, not run. The caller sets:
#   out    the markdown file the figures go to;
#   work   a scratch folder;
#   shown  a sed program that turns a command as run into the command as documented;
#   keep   how many of a command's last output lines to keep (0: all of them).

# run CMD...: runs CMD, appends it, its exit code, its wall-clock time and its output to the
# markdown; exit 3 (no plan, a plan that fails) is a result and does not stop the script.
run() {
    echo "+ $*" >&2
    local start end rc=0
    start=$(date +%s.%N)
    "$@" > "$work/stdout" 2>&1 || rc=$?
    end=$(date +%s.%N)
    if [[ $rc -ne 0 && $rc -ne 3 ]]; then
        cat "$work/stdout" >&2
        exit "$rc"
    fi
    {
        echo '```sh'
        echo "$*" | sed "$shown"
        echo '```'
        echo
        echo "exit $rc, $(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}') s wall clock"
        echo
        echo '```'
        if [[ $keep -gt 0 ]]; then tail -n "$keep" "$work/stdout"; else cat "$work/stdout"; fi
        echo '```'
        echo
    } >> "$out"
}
