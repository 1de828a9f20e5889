//! Criterion benchmark of the pictures of a 100-step episode: the household floor plan with both
//! agents' 100-step paths (as `goma render` writes it, and as 100 `rgb_array` frames), and an
//! Overcooked GIF of 101 frames (the start and 100 steps).

use criterion::{criterion_group, criterion_main, Criterion};
use goma_envs::household::env::World;
use goma_envs::household::{builtin_episodes, Verb};
use goma_envs::overcooked::{builtin_level, render, Action, Kitchen};
use goma_envs::picture::encode::{self, Format};
use goma_envs::picture::floor_plan::{Panel, Watcher};
use goma_envs::picture::household::draw_file;
use goma_envs::picture::{load_font, Frame};

/// A household world stepped 100 times, both agents walking from one thing to the next, traced.
fn household_watcher() -> (World, Watcher) {
    let mut world = World::new(builtin_episodes().expect("built-in scenarios").remove(0));
    let mut watcher = Watcher::new(&world).expect("built-in scenarios have geometry");
    let walks: Vec<usize> =
        world.actions().iter().enumerate().filter(|(_, l)| l.verb == Verb::Walk).map(|(i, _)| i + 1).collect();
    for t in 0..100 {
        world.step([walks[t * 7 % walks.len()], walks[t * 11 % walks.len()]]).expect("walks are actions");
        watcher.record(&world, &[]);
    }
    (world, watcher)
}

fn pictures(c: &mut Criterion) {
    let (_, watcher) = household_watcher();
    let dir = std::env::temp_dir().join(format!("goma-bench-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let mut group = c.benchmark_group("render");
    group.sample_size(10);
    if load_font().is_ok() {
        let panel = [Panel { plan: watcher.plan(), trace: watcher.trace(), title: "bench".into() }];
        group.bench_function("household_plan_100_steps_png", |b| {
            b.iter(|| draw_file(&panel, Format::Png, &dir.join("plan.png")).expect("drawn"));
        });
        group.bench_function("household_plan_100_steps_svg", |b| {
            b.iter(|| draw_file(&panel, Format::Svg, &dir.join("plan.svg")).expect("drawn"));
        });
    }
    group.bench_function("household_rgb_array_frame", |b| b.iter(|| std::hint::black_box(watcher.frame())));
    let level = builtin_level("burger").expect("built-in level");
    group.bench_function("overcooked_100_steps_gif", |b| {
        b.iter(|| {
            let mut k = Kitchen::new(&level, 2).expect("two agents");
            let mut frames: Vec<Frame> = vec![render::render(&k)];
            for t in 0..100usize {
                k.step(&[Action::ALL[t * 7 % 5], Action::ALL[t * 3 % 5]]);
                frames.push(render::render(&k));
            }
            let notes = vec![String::new(); frames.len()];
            encode::write_gif(&dir.join("kitchen.gif"), &frames, &notes, 25).expect("written");
        });
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, pictures);
criterion_main!(benches);
