//! Helpers of the crate's unit tests: the bundled robot and a seeded generator.

use crate::robot::Robot;

/// The bundled 30-joint humanoid.
pub(crate) fn gaitbot() -> Robot {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/gaitbot.toml");
    Robot::load(path).expect("bundled model loads")
}

/// A seeded uniform generator (xorshift64*).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (x as f64 / (1u64 << 53) as f64)
    }
}
