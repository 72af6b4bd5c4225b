//! Memory latency of this machine against working-set size: a dependent pointer chase
//! through a random cycle of 64-byte lines, on 2 MiB pages (as the engine's large arrays
//! are). Shows where the caches this VM really gives a process end (the caches its CPU
//! reports can be larger than the share a guest sees), which is what sets the cost of an
//! event in systems of 10⁵–10⁶ disks.
//!   cargo bench --bench latency

use std::time::Instant;

fn main() {
    println!("| working set | ns per dependent load |\n|---|---|");
    let mut mb = 1usize;
    while mb <= 256 {
        let lines = (mb << 20) / 64;
        // One u64 per line: `next[8 k]` holds the index (in u64s) of the line after k.
        let mut next: Vec<u64> = granular_edmd::core::mem::filled(lines * 8, 0);
        let mut order: Vec<usize> = (0..lines).collect();
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for k in (1..lines).rev() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            order.swap(k, (s % (k as u64 + 1)) as usize);
        }
        for k in 0..lines {
            next[order[k] * 8] = (order[(k + 1) % lines] * 8) as u64;
        }
        let steps = 10_000_000u64;
        let mut p = 0u64;
        let start = Instant::now();
        for _ in 0..steps {
            p = next[p as usize];
        }
        let ns = start.elapsed().as_secs_f64() * 1e9 / steps as f64;
        println!("| {mb} MiB | {ns:.1} |");
        std::hint::black_box(p);
        mb *= 2;
    }
}
