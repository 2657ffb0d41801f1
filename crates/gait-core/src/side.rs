//! Left or right: a foot, a leg, a hand.

use serde::{Deserialize, Serialize};

/// A side of the robot: the left foot/leg (`+y`) or the right one (`-y`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The left side (`+y`).
    Left,
    /// The right side (`-y`).
    Right,
}

impl Side {
    /// `+1` for the left side, `-1` for the right: the side of the walking line it is on.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

impl std::fmt::Display for Side {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}
