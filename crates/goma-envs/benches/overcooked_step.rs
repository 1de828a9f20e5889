//! Criterion benchmark of the Overcooked kitchen's hot paths for planners: one step of two
//! agents, cloning a state, hashing it, and an observation, on the built-in Burger layout.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use criterion::{criterion_group, criterion_main, Criterion};
use goma_envs::overcooked::{builtin_level, Action, Kitchen};

fn kitchen_ops(c: &mut Criterion) {
    let level = builtin_level("burger").expect("built-in level loads");
    let start = Kitchen::new(&level, 2).expect("two agents");
    let mut group = c.benchmark_group("overcooked");
    group.bench_function("step_100_two_agents", |b| {
        b.iter(|| {
            let mut k = start.clone();
            for t in 0..100usize {
                let acts = [Action::ALL[t * 7 % 5], Action::ALL[t * 3 % 5]];
                std::hint::black_box(k.step(&acts));
            }
            k
        });
    });
    group.bench_function("clone", |b| b.iter(|| std::hint::black_box(start.clone())));
    group.bench_function("hash", |b| {
        b.iter(|| {
            let mut h = DefaultHasher::new();
            start.hash(&mut h);
            h.finish()
        });
    });
    group.bench_function("observe", |b| b.iter(|| std::hint::black_box(start.observe(0))));
    group.finish();
}

criterion_group!(benches, kitchen_ops);
criterion_main!(benches);
