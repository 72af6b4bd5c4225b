#!/usr/bin/env bash
# Side-by-side speed of the 3D engine and Smallenburg's EDMD ("Single" variant: neighbour
# lists, one event per particle; github.com/FSmallenburg/EDMD, not part of this
# repository), collisions per CPU second of the same systems, in interleaved rounds:
# equal elastic spheres in a periodic cube at φ = 0.2 and 0.4 (N = 4000 there, 4096
# here) and φ = 0.2 at about 10⁵ (108 000 there, 103 823 here). Each peer run is built
# from the peer's own source with its four parameters set by sed (run time for about
# 5·10⁶ collisions, FCC start, packing fraction, N; thermostat off) and a line printing
# its collision counter; this engine's rates are the `edmd bench --spheres` rows of the
# same systems (one round each).
#   benches/peer3d.sh PEER_SOURCE_DIR [ROUNDS]   (PEER_SOURCE_DIR holds Single/mdSingle.c)
set -euo pipefail
src=$1; rounds=${2:-3}
cd "$(dirname "$0")/.."
exe=target/release/edmd
[ -x "$exe" ] || cargo build --release
tmp=$(mktemp -d)
cp "$src"/Single/mdSingle.c "$src"/Single/mdSingle.h "$src"/Single/mt19937ar.c "$tmp"/
build() { # name maxtime packfrac N
    sed -e "s/^double maxtime = [0-9.]*;/double maxtime = $2;/" \
        -e "s/^int initialconfig = [0-9];/int initialconfig = 1;/" \
        -e "s/^double packfrac = [0-9.]*;/double packfrac = $3;/" \
        -e "s/^int N = [0-9]*;/int N = $4;/" \
        -e "s/^const int usethermostat = 1;/const int usethermostat = 0;/" \
        -e 's|^\(    printf("Average kinetic energy: %lf\\n", 0.5 \* v2tot / N);\)|\1 printf("Collisions: %u\\n", colcounter);|' \
        "$tmp/mdSingle.c" > "$tmp/$1.c"
    grep -q 'Collisions: %u\\n", colcounter);$' "$tmp/$1.c" || { echo "could not patch the peer's source" >&2; exit 1; }
    gcc -Wall -Ofast -funroll-loops -march=native "$tmp/$1.c" -o "$tmp/$1" -lm
}
build p02 525 0.2 4000
build p04 125 0.4 4000
build p02big 20 0.2 108000
peer() { # binary -> collisions per CPU second
    (cd "$tmp" && /usr/bin/time -f "%U %S" -o "$tmp/t" "./$1" > "$tmp/out")
    python3 - "$tmp/out" "$tmp/t" <<'PY'
import sys
c = [l for l in open(sys.argv[1]) if l.startswith("Collisions:")][-1].split()[1]
u, s = open(sys.argv[2]).read().split()[-2:]
print(f"{int(c) / (float(u) + float(s)):.4e}")
PY
}
ours() { # this engine's three sphere systems, one round
    "$exe" bench --spheres --rounds 1 --json "$tmp/ours.json" > /dev/null
    python3 - "$tmp/ours.json" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))["standard"]
print(" ".join(f"{r['collisions_per_cpu_second']:.4e}" for r in rows if r["name"].startswith("equal spheres")))
PY
}
echo "round | peer φ=0.2 N=4000 | peer φ=0.4 N=4000 | peer φ=0.2 N=108000 | edmd φ=0.2 N=4096, φ=0.4 N=4096, φ=0.2 N=103823"
for k in $(seq "$rounds"); do
    a=$(peer p02); b=$(peer p04); c=$(peer p02big); d=$(ours)
    echo "$k | $a | $b | $c | $d"
done
