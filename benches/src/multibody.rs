//! Inputs of the multibody benches: the two models and seeded random states.

use std::path::PathBuf;

use gait_core::multibody::Model;
use gait_core::robot::{Robot, RobotDescription};

/// The bundled humanoid's description file.
pub fn gaitbot_toml() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/gaitbot.toml"
    ))
}

/// TALOS (`talos_reduced.urdf` of example-robot-data), from `$GAIT_TALOS_URDF` or found in
/// the site-packages of `python3`; `None` when not installed.
pub fn talos_urdf() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("GAIT_TALOS_URDF") {
        return Some(PathBuf::from(p));
    }
    let out = std::process::Command::new("python3")
        .args(["-c", "import sys; print('\\n'.join(sys.path))"])
        .output()
        .ok()?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|dir| {
            let p = PathBuf::from(dir).join(
                "cmeel.prefix/share/example-robot-data/robots/talos_data/robots/talos_reduced.urdf",
            );
            p.is_file().then_some(p)
        })
}

/// A small seeded generator (xorshift64*), uniform in `[lo, hi)`.
pub struct Rng(u64);

impl Rng {
    /// Seeded.
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (x as f64 / (1u64 << 53) as f64)
    }
}

/// `n` random states `(q, v, a)`: base within a metre of `(0, 0, 1)`, a random unit
/// quaternion, joints within their limits, `v` and `a` in `[-2, 2)`.
pub fn random_states(model: &Model, n: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let mut q = vec![0.0; model.nq()];
            for x in &mut q[..3] {
                *x = rng.uniform(-1.0, 1.0);
            }
            q[2] += 1.0;
            let quat: [f64; 4] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            for k in 0..4 {
                q[3 + k] = quat[k] / norm;
            }
            for (j, lim) in model.limits.iter().enumerate() {
                let (lo, hi) = (lim.lower.max(-3.0), lim.upper.min(3.0));
                q[7 + j] = rng.uniform(lo, hi);
            }
            let v = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let a = (0..model.nv()).map(|_| rng.uniform(-2.0, 2.0)).collect();
            (q, v, a)
        })
        .collect()
}

/// TALOS with its description (`models/talos.toml`), `None` when example-robot-data is not
/// installed.
pub fn talos_robot() -> Option<Result<Robot, gait_core::robot::ModelError>> {
    let urdf = talos_urdf()?;
    let toml = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/talos.toml"));
    Some(RobotDescription::from_file(toml).and_then(|d| Robot::from_urdf(urdf, d)))
}
