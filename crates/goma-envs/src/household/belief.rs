//! An agent's level-0 belief over object locations, updated from observations and messages.

use goma_core::{Belief, Categorical, Rng};
use rand::RngExt;

use super::graph::SceneGraph;
use super::layout::{Layout, Observation, Place, PlaceKind};

/// Openable furniture where household items (dishes, food) are usually stored.
pub const STORAGE_CLASSES: [&str; 9] = [
    "fridge",
    "kitchencabinet",
    "cabinet",
    "dishwasher",
    "microwave",
    "stove",
    "oven",
    "kitchencounterdrawer",
    "kitchencabinets",
];

/// Prior weight of a place before anything is seen: every surface and floor alike, kitchen-style
/// storage far above other closed furniture (closets, washing machines), which keep a small
/// weight so that an object there is still found eventually.
pub fn place_prior(place: &Place) -> f64 {
    match place.kind {
        PlaceKind::Room | PlaceKind::Surface => 1.0,
        PlaceKind::Container => 0.5,
        PlaceKind::Openable if STORAGE_CLASSES.contains(&place.class.as_str()) => 1.0,
        PlaceKind::Openable => 0.05,
    }
}

/// A factored belief over the locations of the layout's tracked objects (one factor per object).
#[derive(Debug, Clone)]
pub struct LocationBelief {
    /// The factored belief.
    pub belief: Belief,
    prior: Categorical,
}

impl LocationBelief {
    /// The commonsense prior over places (never "in someone's hands") for every object.
    pub fn uninformed(layout: &Layout) -> Self {
        let mut w: Vec<f64> = layout.places.iter().map(place_prior).collect();
        w.extend(std::iter::repeat_n(0.0, layout.domain() - layout.places.len()));
        let prior = Categorical::from_weights(w).expect("a layout has at least one room");
        Self { belief: Belief::new(vec![prior.clone(); layout.objects.len()]), prior }
    }

    /// The initial belief: each object's true location is known with probability `p_known`,
    /// unless `forced` settles it (`Some(known)`; see [`super::agents::starting_knowledge`]).
    /// Every object draws from `rng` either way, so a forced object leaves the others' draws
    /// as they are without it.
    pub fn initial(layout: &Layout, graph: &SceneGraph, p_known: f64, forced: &[Option<bool>], rng: &mut Rng) -> Self {
        let mut b = Self::uninformed(layout);
        for (i, &o) in layout.objects.iter().enumerate() {
            let drawn = rng.random_bool(p_known.clamp(0.0, 1.0));
            let known = forced.get(i).copied().flatten().unwrap_or(drawn);
            if let (true, Some(v)) = (known, layout.locate(graph, o)) {
                b.belief.factor_mut(i).observe(v);
            }
        }
        b
    }

    /// Take in an observation made from `seat`.
    pub fn observe(&mut self, layout: &Layout, obs: &Observation, seat: usize) {
        observe_into(&mut self.belief, &self.prior, layout, obs, seat);
    }

    /// The prior every unobserved object starts from.
    pub fn prior(&self) -> &Categorical {
        &self.prior
    }

    /// Take in a location stated in a message (a share, or an answer to a question).
    pub fn tell(&mut self, object: usize, value: usize) {
        self.belief.factor_mut(object).observe(value);
    }

    /// Probability that object `i` is at `value`.
    pub fn prob(&self, i: usize, value: usize) -> f64 {
        self.belief.factor(i).prob(value)
    }

    /// Whether object `i`'s location is known (entropy below `h_max`).
    pub fn knows(&self, i: usize, h_max: f64) -> bool {
        self.belief.entropy(i) < h_max
    }
}

/// Fold an observation made from `seat` into a location belief: seen objects become certain;
/// unseen ones lose the places the agent sees into and the hands it can see. An object that has
/// moved where the agent did not look falls back to `prior` outside what it sees.
pub fn observe_into(belief: &mut Belief, prior: &Categorical, layout: &Layout, obs: &Observation, seat: usize) {
    let mut seen = vec![false; layout.objects.len()];
    for &(i, v) in &obs.seen {
        belief.factor_mut(i).observe(v);
        seen[i] = true;
    }
    let mut ruled: Vec<usize> = obs.open_places.clone();
    ruled.push(layout.held_value(seat));
    ruled.extend(obs.co_located.iter().map(|&s| layout.held_value(s)));
    let mask = |v: usize| if ruled.contains(&v) { 0.0 } else { 1.0 };
    for (i, was_seen) in seen.iter().enumerate() {
        if *was_seen {
            continue;
        }
        if !belief.factor_mut(i).condition(mask) {
            let mut reset = prior.clone();
            if !reset.condition(mask) {
                reset = prior.clone();
            }
            belief.set_factor(i, reset);
        }
    }
}
