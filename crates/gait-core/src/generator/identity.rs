//! The identity of a generator: what a pattern was made with.

use std::fmt::Write;

use crate::robot::Robot;

use super::GeneratorConfig;

/// A fingerprint of what a generator's patterns are made of: its robot (the model's
/// inertias, joint placements, axes and limits, names; the description) and the parameters
/// that shape a pattern (sampling, swing, double support, ZMP filter, rest time, the whole
/// filter configuration), a 64-bit FNV-1a hash of their exact values (every `f64` in its
/// shortest round-trip form). The buffer sizes (`max_duration`, `max_steps`), `strict` and the
/// swing limits a regeneration must respect are left out: they decide whether a pattern is
/// made, not what it holds, so a generator that differs only there may continue another's
/// pattern. Stored in every [`super::Pattern`], so that a regeneration refuses a pattern
/// another robot or configuration made, even when the joint names and sizes match.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct GeneratorId(pub u64);

/// FNV-1a over the bytes written to it.
struct Fnv(u64);

impl Write for Fnv {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for b in s.bytes() {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        Ok(())
    }
}

impl GeneratorId {
    /// The identity of a generator of `robot` with `config` (construction time: formats the
    /// robot's description, no allocation beyond the formatter's).
    pub fn of(robot: &Robot, config: &GeneratorConfig) -> Self {
        let mut h = Fnv(0xcbf2_9ce4_8422_2325);
        // Writing into the hasher cannot fail.
        let c = config;
        let _ = write!(
            h,
            "{robot:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            c.dt, c.swing_height, c.double_support, c.zmp_filter_window, c.rest_time, c.filter
        );
        GeneratorId(h.0)
    }
}
