//! Joint limits in the leg IK: wrapping an angle into its limits, measuring a violation, and
//! the joint names the limit errors carry.

use super::LegChain;

/// A joint's URDF name held inline, so that the errors raised on the hot path stay `Copy`:
/// up to [`JointName::CAPACITY`] bytes; a longer name is cut at a character boundary and
/// shown with a trailing `...`.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct JointName {
    bytes: [u8; JointName::CAPACITY],
    len: u8,
    cut: bool,
}

impl JointName {
    /// The longest name held whole (bytes).
    pub const CAPACITY: usize = 22;

    /// `name`, cut to [`JointName::CAPACITY`] bytes if longer.
    pub fn new(name: &str) -> JointName {
        let mut len = name.len().min(Self::CAPACITY);
        while !name.is_char_boundary(len) {
            len -= 1;
        }
        let mut bytes = [0; Self::CAPACITY];
        bytes[..len].copy_from_slice(&name.as_bytes()[..len]);
        JointName {
            bytes,
            len: len as u8,
            cut: len < name.len(),
        }
    }

    /// The name (its first [`JointName::CAPACITY`] bytes).
    pub fn as_str(&self) -> &str {
        // Cut at a character boundary of a `&str` in `new`.
        std::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("?")
    }
}

impl std::fmt::Display for JointName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())?;
        if self.cut {
            f.write_str("...")?;
        }
        Ok(())
    }
}

impl std::fmt::Debug for JointName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "\"{self}\"")
    }
}

/// Round-off the closed forms allow beyond a joint limit (the Newton polish and the final
/// check settle it).
pub(super) const LIMIT_ROUND_OFF: f64 = 1e-12;

/// `x` shifted by a multiple of 2 pi into `[lower, upper]` where possible.
pub(super) fn wrap_into(x: f64, lower: f64, upper: f64) -> f64 {
    use std::f64::consts::TAU;
    let mut y = x;
    if y < lower {
        y += TAU * ((lower - y) / TAU).ceil();
    } else if y > upper {
        y -= TAU * ((y - upper) / TAU).ceil();
    }
    if y >= lower && y <= upper {
        y
    } else {
        x
    }
}

impl LegChain {
    /// `value` shifted by a multiple of 2 pi into joint `k`'s limits where possible.
    pub(super) fn wrapped(&self, k: usize, value: f64) -> f64 {
        wrap_into(value, self.lower[k], self.upper[k])
    }

    /// How far `value` lies beyond joint `k`'s limits (0 within them).
    pub(super) fn violation(&self, k: usize, value: f64) -> f64 {
        (self.lower[k] - value).max(0.0) + (value - self.upper[k]).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_names_are_held_whole_or_cut_at_a_character_boundary() {
        assert_eq!(
            JointName::new("leg_left_4_joint").to_string(),
            "leg_left_4_joint"
        );
        let long = "a".repeat(JointName::CAPACITY + 5);
        let cut = JointName::new(&long);
        assert_eq!(cut.as_str().len(), JointName::CAPACITY);
        assert!(cut.to_string().ends_with("..."));
        // A two-byte character across the capacity is left out whole.
        let accented = format!("{}é", "a".repeat(JointName::CAPACITY - 1));
        assert_eq!(
            JointName::new(&accented).as_str(),
            &accented[..JointName::CAPACITY - 1]
        );
    }
}
