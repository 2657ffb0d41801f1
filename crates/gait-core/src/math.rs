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
