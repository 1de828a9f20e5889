//! `goma bench`: decision times of each domain, measured the same way for any caller.

use std::path::PathBuf;
use std::time::Instant;

use crate::error::Error;
use crate::experiment::settings::Settings;
use crate::experiment::settings::SettingsError;
use crate::household::runner::{benchmark_states, value_benchmark_states};
use crate::overcooked::{run_episode_timed, DecisionTimes, Level, OvercookedMethod};

/// What to measure: every particle count × thread count, `reps` repetitions each.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BenchPlan {
    /// Particle counts L.
    pub particles: Vec<usize>,
    /// Worker thread counts.
    pub threads: Vec<usize>,
    /// Repetitions (household: of each decision state; Overcooked: runs of each recipe).
    pub reps: usize,
    /// Whose decisions: `goma` (KL) or `goma-value` (play-outs).
    pub value: bool,
    /// Overcooked: the levels of this file or folder instead of the built-in recipes.
    pub levels: Option<PathBuf>,
}

impl BenchPlan {
    fn check(&self) -> Result<(), SettingsError> {
        if self.particles.contains(&0) || self.threads.contains(&0) || self.reps == 0 {
            return Err(SettingsError::value("bench", "--particles, --threads and --reps take positive numbers"));
        }
        Ok(())
    }

    /// Run `measure(particles)` for every particle count on a pool of every thread count.
    fn each<T: Send>(&self, mut measure: impl FnMut(usize, usize) -> Result<T, Error> + Send) -> Result<Vec<T>, Error> {
        self.check()?;
        let mut out = Vec::new();
        for &particles in &self.particles {
            for &threads in &self.threads {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| SettingsError::value("threads", format!("cannot start worker threads: {e}")))?;
                out.push(pool.install(|| measure(particles, threads))?);
            }
        }
        Ok(out)
    }
}

/// One measurement: a JSON record and its line for a table.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchRow {
    /// The record (what `goma bench --json` prints).
    pub record: serde_json::Value,
    /// The same, as one human-readable line.
    pub line: String,
}

/// The value at quantile `q` of sorted samples (NaN when there are none).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Household: one GOMA decision (particle propagation and every planner call) on fixed
/// mid-episode states, `reps` times each; with `value`, goma-value's (its play-outs).
pub(super) fn household(plan: &BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<BenchRow>, Error> {
    plan.check()?;
    if plan.levels.is_some() {
        return Err(SettingsError::value(
            "bench",
            "--levels takes Overcooked levels; the household bench decides on fixed states",
        )
        .into());
    }
    if plan.value {
        return household_value(plan, note);
    }
    let states = benchmark_states()?;
    note(&format!("household bench: {} decision states, {} repetitions each", states.len(), plan.reps));
    plan.each(|particles, threads| {
        let (mut times, mut calls) = (Vec::new(), Vec::new());
        for (k, s) in states.iter().enumerate() {
            for _ in 0..plan.reps {
                let start = Instant::now();
                let (_, c) = s.decide(particles);
                let ms = start.elapsed().as_secs_f64() * 1e3;
                if std::env::var_os("GOMA_BENCH_VERBOSE").is_some() {
                    note(&format!("state {k}: {ms:.2} ms, {c} planner calls"));
                }
                times.push(ms);
                calls.push(c as f64);
            }
        }
        times.sort_by(f64::total_cmp);
        let (p50, p99, mean_calls) = (percentile(&times, 0.5), percentile(&times, 0.99), crate::experiment::stats::mean(&calls));
        Ok(BenchRow {
            record: serde_json::json!({
                "particles": particles,
                "threads": threads,
                "p50_ms": p50,
                "p99_ms": p99,
                "planner_calls_mean": mean_calls,
            }),
            line: format!(
                "particles {particles:>4}  threads {threads}  p50 {p50:>8.2} ms  p99 {p99:>8.2} ms  planner calls {mean_calls:>7.1}"
            ),
        })
    })
}

/// Household goma-value: the assistant's speech and action (every play-out of its decision) on
/// the fixed mid-episode states of [`value_benchmark_states`] (the complementary condition),
/// `reps` times each.
fn household_value(plan: &BenchPlan, note: &(dyn Fn(&str) + Sync)) -> Result<Vec<BenchRow>, Error> {
    plan.each(|particles, threads| {
        let settings = Settings {
            particles: Some(particles),
            knowledge: Some(crate::household::agents::Knowledge::Complementary),
            ..Default::default()
        };
        let states = value_benchmark_states(&settings.household()?)?;
        note(&format!("household goma-value bench: {} decision states, {} repetitions each", states.len(), plan.reps));
        let mut times = Vec::new();
        for (world, policy) in &states {
            for _ in 0..plan.reps {
                let mut p = policy.clone();
                let start = Instant::now();
                p.speak_and_act(world);
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
        }
        times.sort_by(f64::total_cmp);
        let (p50, p99) = (percentile(&times, 0.5), percentile(&times, 0.99));
        Ok(BenchRow {
            record: serde_json::json!({
                "method": "goma-value",
                "particles": particles,
                "threads": threads,
                "p50_ms": p50,
                "p99_ms": p99,
            }),
            line: format!(
                "goma-value  particles {particles:>4}  threads {threads}  p50 {p50:>8.2} ms  p99 {p99:>8.2} ms"
            ),
        })
    })
}

/// Overcooked: the simulated human's and the GOMA assistant's decision time per step over GOMA
/// (or, with `value`, goma-value) episodes of `levels` (the built-in recipes or those of
/// [`BenchPlan::levels`]; runs `0..reps`). The slowest step is reported beside the p99: where the
/// agents share a room, a level's first step searches the team's joint plan
/// ([`crate::overcooked::joint::together`]), remembered for the later runs.
pub(super) fn overcooked(
    plan: &BenchPlan,
    levels: &[Level],
    note: &(dyn Fn(&str) + Sync),
) -> Result<Vec<BenchRow>, Error> {
    plan.check()?;
    note(&format!("overcooked bench: {} levels x {} runs of GOMA episodes", levels.len(), plan.reps));
    plan.each(|particles, threads| {
        let settings = Settings { particles: Some(particles), ..Settings::default() };
        let config = settings.overcooked()?;
        let mut times = DecisionTimes::default();
        for level in levels {
            for run in 0..plan.reps as u32 {
                let method = if plan.value { OvercookedMethod::GomaValue } else { OvercookedMethod::Goma };
                run_episode_timed(level, method, run, 0, &config, Some(&mut times))?;
            }
        }
        let (mut h, mut g) = (times.human_ms, times.assistant_ms);
        h.sort_by(f64::total_cmp);
        g.sort_by(f64::total_cmp);
        let [h50, h99, g50, g99] =
            [percentile(&h, 0.5), percentile(&h, 0.99), percentile(&g, 0.5), percentile(&g, 0.99)];
        let [hmax, gmax] = [h.last().copied().unwrap_or(0.0), g.last().copied().unwrap_or(0.0)];
        Ok(BenchRow {
            record: serde_json::json!({
                "domain": "overcooked",
                "method": if plan.value { "goma-value" } else { "goma" },
                "particles": particles,
                "threads": threads,
                "steps": h.len(),
                "human_p50_ms": h50,
                "human_p99_ms": h99,
                "goma_p50_ms": g50,
                "goma_p99_ms": g99,
                "human_max_ms": hmax,
                "goma_max_ms": gmax,
            }),
            line: format!(
                "particles {particles:>4}  threads {threads}  human p50 {h50:>7.3} ms  p99 {h99:>7.3} ms  max {hmax:>8.1} ms   goma p50 {g50:>8.3} ms  p99 {g99:>8.3} ms  max {gmax:>8.1} ms  ({} steps)",
                h.len()
            ),
        })
    })
}
