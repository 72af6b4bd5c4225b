# Sourced by the valgrind benches: `two_lengths TOOL N ARGS...` runs
# `edmd bench scenes/elastic-mono.toml --n N` under valgrind's TOOL with ARGS twice, with
# 200000 and 400000 timed collisions after the same warm-up (the two in parallel),
# writing "$tmp/N-C.out" (the tool's output), .json and .err. The differences of the two
# runs' counts over the difference of their event counts give the cost of one event, free
# of start-up. Needs $exe (the edmd binary) and $tmp.
two_lengths() {
    local tool=$1 n=$2 c p pids=()
    shift 2
    for c in 200000 400000; do
        valgrind --tool="$tool" "$@" --"$tool"-out-file="$tmp/$n-$c.out" \
            "$exe" bench scenes/elastic-mono.toml --n "$n" --collisions "$c" \
            --json "$tmp/$n-$c.json" >/dev/null 2>"$tmp/$n-$c.err" &
        pids+=($!)
    done
    # Each run's own status, so that a failed run stops the bench (set -e).
    for p in "${pids[@]}"; do
        wait "$p"
    done
}
