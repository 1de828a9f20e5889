//! Explicit, reproducible randomness.
//!
//! Every random choice in goma flows from a `u64` seed. Sub-streams (one per episode, per agent,
//! per particle) are derived with [`derive_seed`], so results never depend on thread scheduling.

use rand::SeedableRng;

/// The random generator used throughout goma (ChaCha8: fast, portable, stable across platforms).
pub type Rng = rand::rngs::ChaCha8Rng;

/// A generator seeded from `seed`.
pub fn seeded_rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// An exact copy of `rng`: the same seed, stream and position, so both draw the same numbers
/// from here on (the generator itself is not `Clone`, so that no stream is duplicated by accident).
///
/// ```
/// use goma_core::{copy_rng, seeded_rng};
/// use rand::RngExt;
/// let mut rng = seeded_rng(7);
/// let _: u64 = rng.random();
/// let mut copy = copy_rng(&rng);
/// assert_eq!(rng.random::<u64>(), copy.random::<u64>());
/// ```
pub fn copy_rng(rng: &Rng) -> Rng {
    Rng::deserialize_state(&rng.serialize_state())
}

/// Derive an independent sub-seed from a base seed and a path of labels (splitmix64 mixing).
///
/// ```
/// use goma_core::derive_seed;
/// assert_eq!(derive_seed(7, &[1, 2]), derive_seed(7, &[1, 2]));
/// assert_ne!(derive_seed(7, &[1, 2]), derive_seed(7, &[2, 1]));
/// ```
pub fn derive_seed(base: u64, path: &[u64]) -> u64 {
    let mut state = base ^ 0x9E37_79B9_7F4A_7C15;
    for &label in path {
        state = splitmix(state ^ splitmix(label.wrapping_add(0xD1B5_4A32_D192_ED03)));
    }
    splitmix(state)
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
