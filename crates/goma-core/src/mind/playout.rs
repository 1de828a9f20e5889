//! GOMA-value's decision by play-outs: a candidate utterance is worth what it saves the team
//! when the rest of the episode is *played out* — once with the utterance said now and once
//! silent, on the same sampled world with the same random numbers (common random numbers, so
//! silence against itself saves exactly 0) — and the speaker does not fool itself with the
//! best of many noisy estimates (the winner's curse):
//!
//! 1. **Selection.** On `playouts` samples `j` (seeds derived from the decision's seed and
//!    `[0, j]`), every candidate `k` and silence are played out; candidate `k`'s saving is the
//!    mean of `c_j(∅) − c_j(k)`. The best candidate is kept if its mean saving exceeds its price.
//! 2. **Estimation.** On `playouts` *independent* samples (seeds `[1, j]`) only the kept
//!    candidate and silence are played out. It is said only when the lower confidence bound of
//!    that mean saving, `mean − z · sd / √n` (the normal quantile `z` of `confidence`, one-sided),
//!    exceeds the price.
//!
//! The domain supplies the play-out: a deterministic function of the candidate (or silence)
//! and the sample's seed returning the team's cost from now on, the utterance's own price left
//! out. Play-outs run in parallel (rayon); each is a function of its seed alone, so the decision
//! is the same for any number of threads.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::seed::derive_seed;

/// How GOMA-value plays the team out. Defaults: 16 play-outs per set, a horizon of 100 steps
/// (a whole household episode), at most 8 candidates, 90% one-sided confidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlayoutConfig {
    /// Play-outs per candidate in each of the two sets (selection, estimation).
    pub playouts: usize,
    /// Most steps a play-out runs before it is cut (both branches are cut alike).
    pub horizon: u32,
    /// Most candidate utterances played out per decision (the domain's cheap bound orders them).
    pub candidates: usize,
    /// One-sided confidence of the lower bound a saving must clear, in (0, 1).
    pub confidence: f64,
}

impl Default for PlayoutConfig {
    fn default() -> Self {
        Self { playouts: 16, horizon: 100, candidates: 8, confidence: 0.9 }
    }
}

impl PlayoutConfig {
    /// The normal quantile of [`PlayoutConfig::confidence`].
    pub fn z(&self) -> f64 {
        normal_quantile(self.confidence)
    }
}

/// One sample of a set: its index among the set's `of` samples (for stratified draws: sample
/// `index` of `of` may take the `index`-th particle, the `index`-th stratum of a posterior) and
/// the seed of everything else it draws. Both branches of a comparison get the same sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sample {
    /// Its index in the set.
    pub index: usize,
    /// The set's size.
    pub of: usize,
    /// Its seed.
    pub seed: u64,
}

/// The outcome of one play-out decision.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayoutDecision {
    /// The candidate said (`None`: silence).
    pub chosen: Option<usize>,
    /// Each candidate's mean saving on the selection set (its price not taken off).
    pub selection: Vec<f64>,
    /// The kept candidate's saving on the independent set: `(mean, lower confidence bound)`.
    pub estimate: Option<(usize, f64, f64)>,
    /// Play-outs run.
    pub playouts: usize,
}

/// Decide among `candidates` utterances, each of price `price`, by playing the team out with
/// `play(candidate, sample)` (`None`: silence; the cost from now on, price excluded). A
/// non-finite cost makes that sample's difference count as no saving.
pub fn decide_by_playouts<P>(
    candidates: usize,
    price: f64,
    config: &PlayoutConfig,
    seed: u64,
    play: P,
) -> PlayoutDecision
where
    P: Fn(Option<usize>, Sample) -> f64 + Sync,
{
    let n = config.playouts.max(1);
    if candidates == 0 {
        return PlayoutDecision { chosen: None, selection: Vec::new(), estimate: None, playouts: 0 };
    }
    let samples = |set: u64| -> Vec<Sample> {
        (0..n).map(|j| Sample { index: j, of: n, seed: derive_seed(seed, &[set, j as u64]) }).collect()
    };
    let selection_seeds = samples(0);
    let options: Vec<Option<usize>> = std::iter::once(None).chain((0..candidates).map(Some)).collect();
    let costs = play_all(&selection_seeds, &options, &play);
    let selection: Vec<f64> = (1..options.len())
        .map(|k| mean(&(0..n).map(|j| saving(costs[j][0], costs[j][k])).collect::<Vec<_>>()))
        .collect();
    let mut playouts = n * options.len();
    let best = (0..candidates).max_by(|&a, &b| selection[a].total_cmp(&selection[b]).then(b.cmp(&a)));
    let Some(best) = best.filter(|&k| selection[k] > price) else {
        return PlayoutDecision { chosen: None, selection, estimate: None, playouts };
    };
    let estimation_seeds = samples(1);
    let costs = play_all(&estimation_seeds, &[None, Some(best)], &play);
    playouts += 2 * n;
    let diffs: Vec<f64> = costs.iter().map(|c| saving(c[0], c[1])).collect();
    let (m, lower) = lower_bound(&diffs, config.z());
    let chosen = (lower > price).then_some(best);
    PlayoutDecision { chosen, selection, estimate: Some((best, m, lower)), playouts }
}

/// Every option played out on every seed, in parallel: `costs[j][k]`.
fn play_all<P>(seeds: &[Sample], options: &[Option<usize>], play: &P) -> Vec<Vec<f64>>
where
    P: Fn(Option<usize>, Sample) -> f64 + Sync,
{
    let jobs: Vec<(usize, usize)> = (0..seeds.len()).flat_map(|j| (0..options.len()).map(move |k| (j, k))).collect();
    let flat: Vec<f64> = jobs.par_iter().map(|&(j, k)| play(options[k], seeds[j])).collect();
    flat.chunks(options.len()).map(<[f64]>::to_vec).collect()
}

/// What saying saved on one sample: the silent cost less the spoken one (0 when either is not
/// finite).
fn saving(silent: f64, spoken: f64) -> f64 {
    if silent.is_finite() && spoken.is_finite() {
        silent - spoken
    } else {
        0.0
    }
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// The mean of `xs` and its lower bound `mean − z · sd / √n` (the sample standard deviation;
/// with one sample the bound is the mean).
fn lower_bound(xs: &[f64], z: f64) -> (f64, f64) {
    let m = mean(xs);
    if xs.len() < 2 {
        return (m, m);
    }
    let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
    (m, m - z * (var / xs.len() as f64).sqrt())
}

/// The standard normal quantile of `p` in (0, 1) (Acklam's rational approximation, relative
/// error below 1.2e-9); ±infinity at the ends.
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] =
        [7.784_695_709_041_462e-3, 3.224_671_290_700_398e-1, 2.445_134_137_142_996, 3.754_408_661_907_416];
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5])
            / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    if p < 0.02425 {
        tail(p)
    } else if p > 1.0 - 0.02425 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::seeded_rng;
    use rand::RngExt;

    #[test]
    fn the_normal_quantile_matches_known_values() {
        for (p, z) in [(0.5, 0.0), (0.9, 1.281_551_565_5), (0.975, 1.959_963_985), (0.01, -2.326_347_874)] {
            assert!((normal_quantile(p) - z).abs() < 1e-6, "{p}: {}", normal_quantile(p));
        }
    }

    #[test]
    fn silence_against_itself_saves_exactly_nothing() {
        // Candidate 0 is silence in other words: the same cost on every seed.
        let play = |_: Option<usize>, s: Sample| 10.0 + (s.seed % 7) as f64;
        let d = decide_by_playouts(1, 0.0, &PlayoutConfig::default(), 3, play);
        assert_eq!(d.selection, vec![0.0]);
        assert_eq!(d.chosen, None);
    }

    #[test]
    fn a_candidate_that_saves_three_steps_is_said() {
        let play = |k: Option<usize>, s: Sample| {
            let noise = seeded_rng(s.seed).random_range(0.0..4.0);
            20.0 + noise - if k == Some(1) { 3.0 } else { 0.0 }
        };
        let d = decide_by_playouts(3, 1.0, &PlayoutConfig::default(), 9, play);
        assert_eq!(d.chosen, Some(1), "{d:?}");
        assert!((d.selection[1] - 3.0).abs() < 1e-9);
    }

    #[test]
    fn twenty_noisy_candidates_that_save_nothing_are_not_said() {
        // Each candidate's play-out is the silent cost plus noise of its own (sd 2): the best of
        // twenty selection means is often above the price of 1; the independent estimate is not.
        let play = |k: Option<usize>, s: Sample| {
            let seed = s.seed;
            let base = 30.0 + seeded_rng(seed).random_range(-5.0..5.0);
            match k {
                None => base,
                Some(k) => {
                    base + 2.0 * normal_quantile(seeded_rng(derive_seed(seed, &[k as u64])).random_range(0.001..0.999))
                }
            }
        };
        let config = PlayoutConfig::default();
        let mut said = 0;
        let mut cursed = 0;
        for seed in 0..200 {
            let d = decide_by_playouts(20, 1.0, &config, seed, play);
            said += usize::from(d.chosen.is_some());
            cursed += usize::from(d.estimate.is_some());
        }
        assert!(said * 100 <= 5 * 200, "spoke {said} times of 200");
        assert!(cursed > 0, "the selection alone would have spoken: the test must show the curse");
    }

    #[test]
    fn the_decision_is_the_same_on_any_number_of_threads() {
        let play = |k: Option<usize>, s: Sample| {
            f64::from(seeded_rng(s.seed).random_range(0..10u32)) - k.map_or(0.0, |k| k as f64 * 0.9)
        };
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let a = one.install(|| decide_by_playouts(4, 1.0, &PlayoutConfig::default(), 5, play));
        let b = two.install(|| decide_by_playouts(4, 1.0, &PlayoutConfig::default(), 5, play));
        assert_eq!(a, b);
    }
}
