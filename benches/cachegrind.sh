#!/usr/bin/env bash
# Cache misses per event against N, simulated by valgrind's cachegrind (a count, not a
# timing: the same for the same binary and inputs whatever else the machine does). The
# simulated caches: L1d 32 KiB 8-way, last level 8 MiB 16-way, 64-byte lines. The CPU
# reports a 32 MiB L3, but a process in this VM sees 8-16 MiB of it, depending on the
# other tenants: a pointer chase (`cargo bench --bench latency`) costs 14-18 ns per load
# up to 4 MiB, 19-38 ns at 8 MiB, 62-116 ns at 16 MiB and 115-157 ns beyond (two runs).
# So "last level" here means, roughly, "goes to DRAM". LL=size,ways,line
# simulates another last level (LL=524288,8,64: the 512 KiB L2). Each N is run twice, with C1 and C2 timed collisions after
# the same warm-up; differences over the difference of the event counts give the cost
# of one event, free of start-up. Per event: data reads, L1d read misses, last-level read
# misses, last-level write misses; and the last-level read misses by function.
#   benches/cachegrind.sh [N ...]        (default 1000 100000 1000000; needs valgrind)
#   EDMD=path/to/edmd benches/cachegrind.sh   (another build)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${EDMD:-target/release/edmd}
[ -x "$exe" ] || cargo build --release
ns=(1000 100000 1000000)
[ $# -gt 0 ] && ns=("$@")
tmp=$(mktemp -d)
# shellcheck source=benches/two-lengths.sh
. benches/two-lengths.sh
for n in "${ns[@]}"; do
    two_lengths cachegrind "$n" --cache-sim=yes --D1=32768,8,64 --LL="${LL:-8388608,16,64}"
done
python3 - "$tmp" "${ns[@]}" <<'PY'
import json, re, sys
tmp, ns = sys.argv[1], [int(x) for x in sys.argv[2:]]
def parse(n, c):
    names, tot, fn = None, None, {}
    cur = None
    for line in open(f"{tmp}/{n}-{c}.out"):
        if line.startswith("events:"):
            names = line.split()[1:]
        elif line.startswith("fn="):
            cur = line[3:].strip()
        elif line.startswith("summary:"):
            tot = dict(zip(names, [int(x) for x in line.split()[1:]]))
        elif cur and re.match(r"^\d", line):
            v = [int(x) for x in line.split()[1:]]
            d = fn.setdefault(cur, [0] * len(names))
            for k, x in enumerate(v):
                d[k] += x
    return names, tot, fn
def events(n, c):
    return json.load(open(f"{tmp}/{n}-{c}.json"))["scene"]["events"]
commit = json.load(open(f"{tmp}/{ns[0]}-200000.json"))["scene"]["commit"]
print("| N | data reads per event | L1d read misses | last-level read misses | last-level write misses |")
print("|---|---|---|---|---|")
by_fn = {}
for n in ns:
    names, a, fa = parse(n, 200000)
    _, b, fb = parse(n, 400000)
    d = events(n, 400000) - events(n, 200000)
    per = lambda k: (b[k] - a[k]) / d
    print(f"| {n} | {per('Dr'):.0f} | {per('D1mr'):.2f} | {per('DLmr'):.2f} | {per('DLmw'):.2f} |")
    k = names.index("DLmr")
    rows = []
    for f, v in fb.items():
        x = (v[k] - fa.get(f, [0] * len(names))[k]) / d
        if x > 0.05:
            short = re.sub(r"<[^<>]*>", "", f)
            short = re.sub(r"<[^<>]*>", "", short).split("::")[-1]
            rows.append((x, short))
    by_fn[n] = sorted(rows, reverse=True)[:6]
print()
for n in ns:
    print(f"N = {n}, last-level read misses per event by function: " + "; ".join(f"{name} {x:.2f}" for x, name in by_fn[n]))
print()
print(f"Equal disks, elastic, ν = 0.2. Made by `benches/cachegrind.sh` with the build of commit `{commit}` (valgrind's cachegrind).")
PY
