#!/usr/bin/env bash
# One grid against a mixture's two-level grid, in interleaved rounds of `edmd bench` (one
# core): 1176 disks of radius 1 and large disks of radius q covering the area the paper's
# 120 of radius 2 cover (480/q² of them, mass q²), in the paper's 160 × 160 box (ν ≈ 0.2),
# elastic, no baths. Prints, per size ratio, collisions per CPU second with each grid
# (median of the rounds), their ratio round by round, the crossings per collision and
# the grid that `run.grid = "auto"` picks. A Markdown table.
#   benches/grids.sh [COLLISIONS] [ROUNDS] [Q ...]     (default 1000000 4 2 3 4 6 10)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${EDMD:-target/release/edmd}
[ -x "$exe" ] || cargo build --release
coll=${1:-1000000}
rounds=${2:-4}
shift $(($# < 2 ? $# : 2))
qs=("$@")
[ ${#qs[@]} -gt 0 ] || qs=(2 3 4 6 10)
tmp=$(mktemp -d)
for q in "${qs[@]}"; do
    nl=$(python3 -c "print(round(480 / $q**2))")
    m=$(python3 -c "print(float($q**2))")
    cat >"$tmp/ratio$q.toml" <<EOF
version = 1
name = "ratio$q"
seed = 1
[box]
lx = 160.0
ly = 160.0
[[species]]
name = "small"
radius = 1.0
count = 1176
[[species]]
name = "large"
radius = $(python3 -c "print(float($q))")
mass = $m
count = $nl
[init]
temperature = 1.0
EOF
done
for k in $(seq "$rounds"); do
    for q in "${qs[@]}"; do
        for g in one two auto; do
            # auto is timed once (round 1): it only tells which grid the choice takes.
            [ $g = auto ] && [ "$k" -gt 1 ] && continue
            "$exe" bench "$tmp/ratio$q.toml" --collisions "$coll" --grid $g \
                --json "$tmp/$q-$g-$k.json" >/dev/null 2>&1
        done
    done
done
python3 - "$tmp" "$rounds" "$coll" "${qs[@]}" <<'PY'
import json, statistics, sys
tmp, rounds, coll, qs = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
def s(q, g, k):
    return json.load(open(f"{tmp}/{q}-{g}-{k}.json"))["scene"]
commit = json.load(open(f"{tmp}/{qs[0]}-one-1.json"))["commit"]
print("| size ratio q | large disks | one grid (collisions per CPU second) | two levels | two/one (median; rounds) | crossings per collision, one / two | auto picks |")
print("|---|---|---|---|---|---|---|")
for q in qs:
    one = [s(q, "one", k)["collisions_per_cpu_second"] for k in range(1, rounds + 1)]
    two = [s(q, "two", k)["collisions_per_cpu_second"] for k in range(1, rounds + 1)]
    r = [b / a for a, b in zip(one, two)]
    cr = lambda g: s(q, g, 1)["event_counts"]["cell_crossings"] / s(q, g, 1)["event_counts"]["collisions"]
    auto = "two levels" if s(q, "auto", 1).get("coarse_cells") else "one grid"
    nl = s(q, "one", 1)["n"] - 1176
    print(f"| {q} | {nl} | {statistics.median(one):.3e} | {statistics.median(two):.3e} | "
          f"×{statistics.median(two) / statistics.median(one):.2f} ({min(r):.2f} … {max(r):.2f}) | "
          f"{cr('one'):.2f} / {cr('two'):.2f} | {auto} |")
print(f"\n`benches/grids.sh {coll} {rounds} {' '.join(qs)}`: {rounds} interleaved rounds of `edmd bench SCENE "
      f"--collisions {coll} --grid one|two` (warm-up included), the build of commit `{commit}`.")
PY
