//! Keyed random streams.
//!
//! Every random draw in a campaign comes from a stream keyed by (campaign seed, run index,
//! stream name). The key is hashed with BLAKE3 in key-derivation mode into a 256-bit ChaCha8
//! seed, so a run's random inputs are a pure function of its identity: they do not depend on
//! thread count, scheduling, the resume point, or which other streams exist. Switching one
//! dispersion off leaves every other draw unchanged.
//!
//! ChaCha8 (`rand::rngs::ChaCha8Rng`, chacha20 crate) is a portable generator with a fixed
//! output sequence, unlike `StdRng`/`SmallRng` whose output may change between rand releases.

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

/// The generator type used for every stream.
pub type StreamRng = ChaCha8Rng;

/// Domain-separation context of the key derivation. Changing it changes every draw.
const CONTEXT: &str = "sortie 2026-12 per-run random stream v1";

/// The random stream for (`seed`, `run_index`, `stream`).
#[must_use]
pub fn stream(seed: u64, run_index: u64, stream: &str) -> StreamRng {
    let mut h = blake3::Hasher::new_derive_key(CONTEXT);
    h.update(&seed.to_le_bytes());
    h.update(&run_index.to_le_bytes());
    h.update(&(stream.len() as u64).to_le_bytes());
    h.update(stream.as_bytes());
    ChaCha8Rng::from_seed(*h.finalize().as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn same_key_same_sequence_different_key_different_sequence() {
        let a: Vec<u64> = (0..4).map(|_| 0).scan(stream(7, 3, "x"), |r, _| Some(r.next_u64())).collect();
        let b: Vec<u64> = (0..4).map(|_| 0).scan(stream(7, 3, "x"), |r, _| Some(r.next_u64())).collect();
        assert_eq!(a, b);
        for other in [stream(8, 3, "x"), stream(7, 4, "x"), stream(7, 3, "y")] {
            let mut o = other;
            assert_ne!(a[0], o.next_u64());
        }
    }

    #[test]
    fn golden_first_draw() {
        // Guards against silent changes of the generator or the key derivation, which would
        // change every campaign's results. Re-mint only with a MODEL_VERSION bump.
        let mut r = stream(42, 0, "dispersion:vehicle.dry_mass_kg");
        let v = r.next_u64();
        assert_eq!(v, GOLDEN);
    }
    const GOLDEN: u64 = 1_787_977_218_976_261_226;
}
