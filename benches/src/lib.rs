//! Shared helpers of the criterion benches (seeded inputs).
