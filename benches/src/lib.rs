//! Shared helpers of the criterion benches (seeded inputs).

pub mod multibody;
