//! Short aliases for the fixed-size nalgebra types used throughout the crate.

/// 3-vector (m, m/s, N, ...).
pub type Vec3 = nalgebra::Vector3<f64>;
/// 6-vector (spatial motion or force, linear part first unless documented otherwise).
pub type Vec6 = nalgebra::Vector6<f64>;
/// 3x3 matrix.
pub type Mat3 = nalgebra::Matrix3<f64>;
/// Unit quaternion (rotation).
pub type Quat = nalgebra::UnitQuaternion<f64>;
/// Rigid transform `a_from_b`.
pub type Iso3 = nalgebra::Isometry3<f64>;
/// Standard gravity used by the generator (m/s^2).
pub const GRAVITY: f64 = 9.81;

/// The rotation by `yaw` (rad) about z: the numbers of
/// `UnitQuaternion::from_euler_angles(0.0, 0.0, yaw)` (`(cos yaw/2, 0, 0, sin yaw/2)`) with
/// one `sin_cos` instead of three; the yawed references of a turning walk take one at every
/// sample.
#[inline]
pub fn yaw_quaternion(yaw: f64) -> Quat {
    let (s, c) = (yaw * 0.5).sin_cos();
    Quat::new_unchecked(nalgebra::Quaternion::new(c, 0.0, 0.0, s))
}

/// Writes every element of `buffer`'s capacity once and leaves it as it was: an operating
/// system maps a buffer's memory on its first write (a page fault per page), so a buffer
/// sized at construction but first written in a control loop would pay for the mapping
/// there, at the first long pattern ([`crate::generator::Pattern::prefault`]).
pub(crate) fn prefault<T: Clone>(buffer: &mut Vec<T>, fill: T) {
    let len = buffer.len();
    buffer.resize(buffer.capacity(), fill);
    buffer.truncate(len);
}

/// `vec![value; n]` with every element written: `vec!` of zeros takes memory the operating
/// system maps lazily, on the first write in the control loop ([`prefault`]).
pub(crate) fn written<T: Clone>(n: usize, value: T) -> Vec<T> {
    let mut buffer = Vec::with_capacity(n);
    buffer.resize(n, value);
    buffer
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;

    /// `yaw_quaternion` is `from_euler_angles(0, 0, yaw)` exactly (the same half-angle
    /// `sin_cos`; the products with the zero roll and pitch left out are exact zeros), over
    /// several turns either way.
    #[test]
    fn yaw_quaternion_equals_the_euler_form() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        for _ in 0..10_000 {
            let yaw = rng.uniform(-20.0, 20.0);
            let euler = Quat::from_euler_angles(0.0, 0.0, yaw);
            assert_eq!(yaw_quaternion(yaw).coords, euler.coords, "yaw {yaw}");
        }
    }
}
