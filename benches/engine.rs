//! Criterion benches: throughput in collisions (the criterion "elements") for the
//! systems of the performance targets, and the event queue on its own. `cargo bench`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use granular_edmd::core::engine::{Control, Engine, NoObserver, Stop};
use granular_edmd::core::queue::Tree;
use granular_edmd::effects::{Baths, Constant, Elastic, Lines, NoBaths, PairRule, dynamics_rng};
use granular_edmd::io::scene::Scene;
use granular_edmd::studies::bench::{engine, mono_scene, paper_scene};
use std::hint::black_box;

const BATCH: u64 = 100_000;

fn advance<P: PairRule, B: Baths>(e: &mut Engine<P, B>) {
    let target = e.sys.tally.collisions + BATCH;
    e.run(
        Stop {
            collisions: target,
            time: None,
        },
        &mut NoObserver,
        &mut Control::none(),
    )
    .unwrap();
}

fn paper(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper mixture N = 1296");
    g.throughput(Throughput::Elements(BATCH));
    let t = paper_scene(0.95, true, None);
    let s = Scene::from_toml(&t, "b").unwrap();
    let lines = Lines::new(s.lines.clone(), 160.0, s.reset_distance, dynamics_rng(1));
    let mut e = engine(&t, Constant(0.95), lines);
    advance(&mut e);
    g.bench_function("baths, r = 0.95", |b| b.iter(|| advance(&mut e)));
    let mut e = engine(&paper_scene(1.0, false, None), Elastic, NoBaths);
    advance(&mut e);
    g.bench_function("elastic, no baths", |b| b.iter(|| advance(&mut e)));
    g.finish();
}

fn mono(c: &mut Criterion) {
    let mut g = c.benchmark_group("equal disks, elastic");
    g.throughput(Throughput::Elements(BATCH));
    g.sample_size(10);
    for (n, nu) in [
        (1_000, 0.2),
        (10_000, 0.2),
        (100_000, 0.2),
        (1_000_000, 0.2),
        (10_000, 0.05),
        (10_000, 0.5),
    ] {
        let mut e = engine(&mono_scene(n, nu, 1), Elastic, NoBaths);
        advance(&mut e);
        g.bench_function(format!("nu = {nu}, N = {n}"), |b| {
            b.iter(|| advance(&mut e))
        });
    }
    g.finish();
}

fn queue(c: &mut Criterion) {
    let mut g = c.benchmark_group("tournament tree");
    for n in [1_000usize, 100_000] {
        let mut t = Tree::new(n);
        let mut s = 1u64;
        for i in 0..n {
            t.update(i, i as f64);
        }
        g.throughput(Throughput::Elements(1000));
        g.bench_function(format!("1000 updates, N = {n}"), |b| {
            b.iter(|| {
                for _ in 0..1000 {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    let i = (s >> 33) as usize % n;
                    let (_, top) = t.top();
                    t.update(i, top + (s >> 40) as f64 * 1e-6);
                }
                black_box(t.top())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, paper, mono, queue);
criterion_main!(benches);
