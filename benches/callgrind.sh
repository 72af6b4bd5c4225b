#!/usr/bin/env bash
# Instructions per event against N, counted by valgrind's callgrind (a count, not a
# timing: the same for the same binary and inputs whatever else the machine does).
# Each N is run twice, with C1 and C2 timed collisions after the same warm-up; the
# difference of the instruction counts over the difference of the event counts is the
# cost of one event, free of start-up and warm-up. Branches are simulated too
# (--branch-sim): mispredicted branches per event, by callgrind's simple predictor
# model (a count, not the real CPU's). Prints a Markdown table.
#   benches/callgrind.sh [N ...]        (default 1000 10000 100000; needs valgrind)
#   EDMD=path/to/edmd benches/callgrind.sh   (another build, e.g. an older commit's)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${EDMD:-target/release/edmd}
[ -x "$exe" ] || cargo build --release
ns=("${@:-1000 10000 100000}")
[ $# -gt 0 ] || ns=(1000 10000 100000)
tmp=$(mktemp -d)
# shellcheck source=benches/two-lengths.sh
. benches/two-lengths.sh
for n in "${ns[@]}"; do
    two_lengths callgrind "$n" --branch-sim=yes
done
commit=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["commit"])' "$tmp/${ns[0]}-200000.json")
python3 - "$tmp" "$commit" "${ns[@]}" <<'PY'
import json, math, sys
tmp, commit, ns = sys.argv[1], sys.argv[2], [int(x) for x in sys.argv[3:]]
def counts(n, c):
    names, tot = None, None
    for line in open(f"{tmp}/{n}-{c}.out"):
        if line.startswith("events:"):
            names = line.split()[1:]
        if line.startswith("summary:") or line.startswith("totals:"):
            tot = [int(x) for x in line.split()[1:]]
    return dict(zip(names, tot))
def ir(n, c):
    return counts(n, c)["Ir"]
def miss(n, c):
    k = counts(n, c)
    return k.get("Bcm", 0) + k.get("Bim", 0)
def ev(n, c):
    return json.load(open(f"{tmp}/{n}-{c}.json"))["scene"]["events"]
rows = []
for n in ns:
    d_ir = ir(n, 400000) - ir(n, 200000)
    d_ev = ev(n, 400000) - ev(n, 200000)
    d_miss = miss(n, 400000) - miss(n, 200000)
    rows.append((n, d_ir / d_ev, d_ev, d_miss / d_ev))
base = rows[0][1]
print("| N | instructions per event | against N = %d | log₂ N | mispredicted branches per event (simulated) |" % rows[0][0])
print("|---|---|---|---|---|")
for n, per, d, m in rows:
    print(f"| {n} | {per:.0f} | ×{per / base:.3f} | {math.log2(n):.1f} | {m:.1f} |")
print()
print(f"Equal disks, elastic, ν = 0.2; {rows[0][2]} events per difference. Made by "
      f"`benches/callgrind.sh` with the build of commit `{commit}` (valgrind's callgrind).")
PY
rm -rf "$tmp"
