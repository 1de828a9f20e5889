//! Criterion benchmark of one GOMA decision (particle update, every planner call, utterance
//! choice) on fixed mid-episode household states. `goma bench household` reports percentiles.

use criterion::{criterion_group, criterion_main, Criterion};
use goma_envs::household::runner::benchmark_states;

fn decision(c: &mut Criterion) {
    let states = benchmark_states().expect("built-in scenarios load");
    let mut group = c.benchmark_group("goma_decision");
    group.sample_size(10);
    for particles in [10usize, 50] {
        group.bench_function(format!("household_{particles}_particles"), |b| {
            b.iter(|| {
                for s in &states {
                    std::hint::black_box(s.decide(particles));
                }
            });
        });
    }
    group.finish();
}

criterion_group!(benches, decision);
criterion_main!(benches);
