//! Shared helpers of the regeneration tests: the bundled robot, scenario files, and the
//! checks that a regenerated pattern joins its old pattern seamlessly.
#![allow(dead_code)]

use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::math::Vec3;
use gait_core::robot::Robot;
use gait_core::scenario::Scenario;

pub fn repo_path(rel: &str) -> String {
    format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"))
}

pub fn robot() -> Robot {
    Robot::load(repo_path("models/gaitbot.toml")).expect("bundled robot")
}

pub fn generator(config: GeneratorConfig) -> Generator {
    Generator::new(&robot(), config).expect("generator")
}

pub fn scenario(name: &str) -> Scenario {
    Scenario::load(repo_path(&format!("scenarios/{name}.toml"))).expect("scenario")
}

/// Every array of `new` before sample `k` equals `old`'s, bit for bit.
pub fn assert_prefix_identical(old: &Pattern, new: &Pattern, k: usize) {
    let (nq, nv) = (old.nq, old.nv);
    assert_eq!(&new.t()[..k], &old.t()[..k], "t");
    assert_eq!(&new.q[..k * nq], &old.q[..k * nq], "q");
    assert_eq!(&new.v[..k * nv], &old.v[..k * nv], "v");
    assert_eq!(&new.a[..k * nv], &old.a[..k * nv], "a");
    macro_rules! same {
        ($($f:ident),*) => {$(
            assert_eq!(&new.$f[..k], &old.$f[..k], stringify!($f));
        )*};
    }
    same!(
        waist,
        waist_velocity,
        waist_acceleration,
        com,
        left_hand,
        right_hand,
        zmp_multibody
    );
    let (fs_new, fs_old) = (&new.filter_states, &old.filter_states);
    assert_eq!(&fs_new.pass1_x[..k], &fs_old.pass1_x[..k], "pass1_x");
    assert_eq!(&fs_new.pass1_y[..k], &fs_old.pass1_y[..k], "pass1_y");
    macro_rules! same_plan {
        ($($f:ident),*) => {$(
            assert_eq!(&new.stage1.$f[..k], &old.stage1.$f[..k], stringify!($f));
        )*};
    }
    same_plan!(
        t,
        com,
        com_vel,
        com_acc,
        left_foot,
        left_foot_vel,
        left_foot_acc,
        right_foot,
        right_foot_vel,
        right_foot_acc,
        zmp_ref,
        phase
    );
    for pass in 0..old.passes.len().min(new.passes.len()) {
        assert_eq!(
            &new.zmp_of_pass(pass)[..k],
            &old.zmp_of_pass(pass)[..k],
            "zmp of pass {pass}"
        );
    }
}

/// The largest jump at the join found by [`join_jumps`], relative to its tolerance.
#[derive(Debug, Clone, Copy, Default)]
pub struct Jumps {
    /// Largest `|D1_new - D1_old| / tol1` over all signals (velocity by central differences).
    pub velocity: f64,
    /// Largest `|D2_new - D2_old| / tol2` (acceleration by second differences).
    pub acceleration: f64,
    /// The signal and component of the worst ratio.
    pub worst: (&'static str, usize),
}

/// Measures the jumps at the join `k_c` of a signal given by its position `pos(p, i, c)` and
/// its (exact) acceleration `acc(p, i, c)` at sample `i`, component `c`.
///
/// Both patterns share position, velocity and acceleration at `k_c` and differ from the jerk
/// on, so the central differences across the join differ from the old pattern's only through
/// `s(k_c + 1)`: with Taylor, `|Δs(k_c + 1)| <= ΔJ dt³ / 6`, hence
/// `|ΔD1| = |Δs| / (2 dt) <= ΔJ dt² / 12` and `|ΔD2| = |Δs| / dt² <= ΔJ dt / 6`, where `ΔJ`
/// bounds the jerk difference over the first regenerated sample. `ΔJ` is taken as twice
/// the sum of the two patterns' mean jerks there, `|a(k_c + 1) - a(k_c)| / dt` from the exact
/// accelerations (the factor 2 covers a jerk that varies within the sample). A jump of the
/// acceleration `Δa` instead would give `ΔD2 ≈ Δa / 2`, of the velocity `Δv` `ΔD1 ≈ Δv / 2`.
/// The ratios to these tolerances are accumulated in `jumps`.
#[allow(clippy::too_many_arguments)]
pub fn join_jumps(
    old: &Pattern,
    new: &Pattern,
    k: usize,
    name: &'static str,
    dims: usize,
    pos: impl Fn(&Pattern, usize, usize) -> f64,
    acc: impl Fn(&Pattern, usize, usize) -> f64,
    jumps: &mut Jumps,
) {
    let dt = old.dt;
    for c in 0..dims {
        let d1 = |p: &Pattern| (pos(p, k + 1, c) - pos(p, k - 1, c)) / (2.0 * dt);
        let d2 =
            |p: &Pattern| (pos(p, k + 1, c) - 2.0 * pos(p, k, c) + pos(p, k - 1, c)) / (dt * dt);
        let mean_jerk = |p: &Pattern| ((acc(p, k + 1, c) - acc(p, k, c)) / dt).abs();
        let dj = 2.0 * (mean_jerk(old) + mean_jerk(new));
        // Floors at the round-off of positions ~1e-12 m.
        let tol1 = dj * dt * dt / 12.0 + 1e-9;
        let tol2 = dj * dt / 6.0 + 1e-7;
        let r1 = (d1(new) - d1(old)).abs() / tol1;
        let r2 = (d2(new) - d2(old)).abs() / tol2;
        if r1.max(r2) > jumps.velocity.max(jumps.acceleration) {
            jumps.worst = (name, c);
        }
        jumps.velocity = jumps.velocity.max(r1);
        jumps.acceleration = jumps.acceleration.max(r2);
    }
}

/// All continuity checks at the join `k`: the states equal at `k` (position, velocity and
/// acceleration of waist, LIPM CoM, feet, joints; position of the multibody CoM, a function of
/// the joints), and the finite-difference jumps of waist, LIPM CoM, feet and joint angles
/// within the discretisation bound of [`join_jumps`]. Returns the jumps.
pub fn assert_continuous(old: &Pattern, new: &Pattern, k: usize) -> Jumps {
    let close = |a: &Vec3, b: &Vec3, tol: f64, what: &str| {
        assert!(
            a.iter().chain(b.iter()).all(|x| x.is_finite()),
            "{what} not finite"
        );
        assert!((a - b).norm() <= tol, "{what} at the join: {a:?} vs {b:?}");
    };
    close(&new.waist[k], &old.waist[k], 1e-12, "waist");
    close(
        &new.waist_velocity[k],
        &old.waist_velocity[k],
        1e-12,
        "waist velocity",
    );
    close(
        &new.waist_acceleration[k],
        &old.waist_acceleration[k],
        1e-9,
        "waist acceleration",
    );
    let (p, o) = (&new.stage1, &old.stage1);
    close(&new.com[k], &old.com[k], 1e-9, "multibody CoM");
    close(&p.com[k], &o.com[k], 1e-12, "LIPM CoM");
    close(&p.com_vel[k], &o.com_vel[k], 1e-12, "LIPM CoM velocity");
    close(&p.com_acc[k], &o.com_acc[k], 1e-9, "LIPM CoM acceleration");
    for (n, a, b) in [
        ("left foot", &p.left_foot, &o.left_foot),
        ("left foot velocity", &p.left_foot_vel, &o.left_foot_vel),
        ("left foot acceleration", &p.left_foot_acc, &o.left_foot_acc),
        ("right foot", &p.right_foot, &o.right_foot),
        ("right foot velocity", &p.right_foot_vel, &o.right_foot_vel),
        (
            "right foot acceleration",
            &p.right_foot_acc,
            &o.right_foot_acc,
        ),
    ] {
        close(&a[k], &b[k], 1e-9, n);
    }
    // Joint angles, rates, accelerations: inverse kinematics of the same references.
    for (what, n, a, b) in [
        ("q", new.nq, &new.q, &old.q),
        ("v", new.nv, &new.v, &old.v),
        ("a", new.nv, &new.a, &old.a),
    ] {
        for i in 0..n {
            let (x, y) = (a[k * n + i], b[k * n + i]);
            assert!(
                (x - y).abs() <= 1e-7 * (1.0 + y.abs()),
                "{what}[{i}] at the join: {x} vs {y}"
            );
        }
    }
    let mut jumps = Jumps::default();
    let (nq, nv) = (old.nq, old.nv);
    join_jumps(
        old,
        new,
        k,
        "waist",
        2,
        |p, i, c| p.waist[i][c],
        |p, i, c| p.waist_acceleration[i][c],
        &mut jumps,
    );
    join_jumps(
        old,
        new,
        k,
        "LIPM CoM",
        2,
        |p, i, c| p.stage1.com[i][c],
        |p, i, c| p.stage1.com_acc[i][c],
        &mut jumps,
    );
    join_jumps(
        old,
        new,
        k,
        "left foot",
        3,
        |p, i, c| p.stage1.left_foot[i][c],
        |p, i, c| p.stage1.left_foot_acc[i][c],
        &mut jumps,
    );
    join_jumps(
        old,
        new,
        k,
        "right foot",
        3,
        |p, i, c| p.stage1.right_foot[i][c],
        |p, i, c| p.stage1.right_foot_acc[i][c],
        &mut jumps,
    );
    // Joint angles: q[7..] against the joint accelerations a[6..].
    join_jumps(
        old,
        new,
        k,
        "joints",
        nq - 7,
        |p, i, c| p.q[i * nq + 7 + c],
        |p, i, c| p.a[i * nv + 6 + c],
        &mut jumps,
    );
    assert!(
        jumps.velocity <= 1.0 && jumps.acceleration <= 1.0,
        "jumps at the join beyond the discretisation bound: {jumps:?}"
    );
    jumps
}

/// Deterministic uniform numbers (xorshift64*), so that a seeded set is the same on every run.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}
