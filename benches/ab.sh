#!/usr/bin/env bash
# Interleaved A/B timing of two edmd builds with `edmd bench` (one core; absolute
# figures drift on a shared host, ratios of interleaved rounds much less). Prints each
# build's collisions per CPU second (per wall second for a build too old to record CPU
# time), round by round, and the medians; then the wall-clock medians.
#   benches/ab.sh OLD_EDMD NEW_EDMD SCENE COLLISIONS ROUNDS [N]
#   e.g. benches/ab.sh /tmp/edmd-old target/release/edmd scenes/elastic-mono.toml 2000000 6 1000000
set -euo pipefail
old=$1; new=$2; scene=$3; coll=$4; rounds=$5; n=${6:-}
tmp=$(mktemp -d)
extra=()
[ -n "$n" ] && extra=(--n "$n")
for k in $(seq "$rounds"); do
    for b in old new; do
        exe=$old; [ $b = new ] && exe=$new
        "$exe" bench "$scene" "${extra[@]}" --collisions "$coll" --json "$tmp/$b-$k.json" >/dev/null 2>&1
    done
done
python3 - "$tmp" "$rounds" <<'PY'
import json, statistics, sys
tmp, rounds = sys.argv[1], int(sys.argv[2])
def rate(b, k, key):
    s = json.load(open(f"{tmp}/{b}-{k}.json"))["scene"]
    return s.get(key, s["collisions_per_second"])
for key, what in (("collisions_per_cpu_second", "per CPU second"), ("collisions_per_second", "per wall second")):
    v = {b: [rate(b, k, key) for k in range(1, rounds + 1)] for b in ("old", "new")}
    print(f"collisions {what}")
    for b in ("old", "new"):
        print(b, " ".join(f"{x:.4e}" for x in v[b]), "median", f"{statistics.median(v[b]):.4e}")
    r = [n / o for o, n in zip(v["old"], v["new"])]
    print("new/old median", f"{statistics.median(v['new']) / statistics.median(v['old']):.4f}", "round by round", " ".join(f"{x:.3f}" for x in r))
PY
