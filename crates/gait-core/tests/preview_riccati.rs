//! The Riccati solution and the gains of the preview controller.

// Inside `mod preview` so that `cargo test -p gait-core preview` selects these tests.
mod preview {
    use gait_core::preview::{dare_residual, PreviewConfig, PreviewGains};
    use nalgebra::{Matrix3, Schur};
    use proptest::prelude::*;

    /// Largest relative DARE residual accepted in these tests (see `dare_residual` for the
    /// norm: Frobenius norm of the residual over that of P).
    const RESIDUAL_TOL: f64 = 1e-9;

    fn grid() -> Vec<PreviewConfig> {
        let mut out = Vec::new();
        for &dt in &[0.005, 0.01, 0.02] {
            for &z in &[0.6, 0.8, 1.0] {
                for &r in &[1e-6, 1e-4] {
                    for &(qe, qx) in &[(1.0, 0.0), (1.0, 1e-2), (10.0, 1.0)] {
                        out.push(
                            PreviewConfig {
                                qe,
                                r,
                                ..PreviewConfig::new(dt, z)
                            }
                            .with_qx_scalar(qx),
                        );
                    }
                }
            }
        }
        // A full (non-diagonal) Qx.
        let mut c = PreviewConfig::new(0.01, 0.8);
        c.qx = Matrix3::new(2.0, 0.5, 0.0, 0.5, 1.0, 0.1, 0.0, 0.1, 0.3);
        out.push(c);
        out
    }

    fn eigen_moduli(g: &PreviewGains) -> Vec<f64> {
        let schur = Schur::try_new(g.closed_loop(), 1e-15, 10_000).expect("schur");
        schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .collect()
    }

    #[test]
    fn residual_small_on_grid() {
        let mut worst: f64 = 0.0;
        for c in grid() {
            let g = PreviewGains::new(&c).expect("gains");
            let (a, b, q, r) = g.augmented_system();
            // Recompute independently of the stored value.
            let res = dare_residual(&a, &b, &q, r, &g.riccati());
            assert!(res < RESIDUAL_TOL, "{c:?}: residual {res:e}");
            assert_eq!(res, g.residual());
            // P symmetric positive definite.
            let p = g.riccati();
            assert!((p - p.transpose()).amax() <= 1e-12 * p.amax());
            let eig = p.symmetric_eigen().eigenvalues;
            assert!(eig.min() > 0.0, "{c:?}: P eigenvalues {eig:?}");
            worst = worst.max(res);
            println!(
                "dt {:5} z {:3} r {:7.0e} qe {:4} qx {:8.3e}: residual {:.2e} in {} iterations, rho {:.6}",
                c.dt,
                c.com_height,
                c.r,
                c.qe,
                c.qx[(0, 0)],
                res,
                g.riccati_iterations(),
                g.spectral_radius()
            );
        }
        println!("worst residual {worst:e}");
    }

    #[test]
    fn closed_loop_stable_on_grid() {
        for c in grid() {
            let g = PreviewGains::new(&c).expect("gains");
            let moduli = eigen_moduli(&g);
            let rho = moduli.iter().copied().fold(0.0, f64::max);
            assert!(rho < 1.0, "{c:?}: eigenvalue moduli {moduli:?}");
            assert!((rho - g.spectral_radius()).abs() < 1e-12);
        }
    }

    /// The slowest closed-loop pole of the cart-table servo is the stable pole of the inverted
    /// pendulum, exp(-sqrt(g/z) dt), whatever the weights (the unstable pendulum pole is
    /// mirrored into it by the optimal controller), in the cheap-control limit: with
    /// R = 1e-6 it is within 1e-5 (measured 2.4e-6 at dt = 0.01, z = 0.6).
    #[test]
    fn slowest_pole_is_pendulum_pole() {
        for &(dt, z) in &[(0.005, 0.8), (0.01, 0.6), (0.02, 1.0)] {
            let c = PreviewConfig::new(dt, z);
            let g = PreviewGains::new(&c).expect("gains");
            let expected = (-(c.gravity / z).sqrt() * dt).exp();
            assert!(
                (g.spectral_radius() - expected).abs() < 1e-5,
                "dt {dt} z {z}: rho {} vs {expected}",
                g.spectral_radius()
            );
        }
    }

    /// Kajita 2003, eq. (11): G_p(1) = -G_i, the preview gains are negative and decay.
    #[test]
    fn preview_gain_shape() {
        for c in grid() {
            let g = PreviewGains::new(&c).expect("gains");
            let gp = g.g_p();
            assert_eq!(gp.len(), (c.horizon / c.dt).round() as usize);
            assert!(g.g_i() > 0.0);
            assert!((gp[0] + g.g_i()).abs() <= 1e-12 * g.g_i(), "{c:?}");
            let tail = gp[gp.len() - 1].abs();
            assert!(
                tail < 0.05 * gp.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                "{c:?}"
            );
        }
    }

    /// With the infinite horizon, `G_x[0] + sum_j G_p(j) = 0`: the law is invariant to a shift
    /// of the reference and of the CoM together (the cart-table model is). The truncated
    /// window misses exactly the tail.
    #[test]
    fn infinite_preview_sum_balances_position_gain() {
        for c in grid() {
            let g = PreviewGains::new(&c).expect("gains");
            let gx0 = g.g_x()[0];
            let bal = gx0 + g.g_p_sum_infinite();
            assert!(bal.abs() < 1e-9 * gx0.abs(), "{c:?}: {bal:e} vs {gx0:e}");
            let finite = gx0 + g.g_p_sum();
            assert!(
                (finite - g.tail_abs_sum()).abs() < 1e-6 * gx0.abs(),
                "{c:?}: {finite:e} vs tail {:e}",
                g.tail_abs_sum()
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn residual_small_random(
            dt in 0.002f64..0.03,
            z in 0.3f64..1.5,
            qe in 0.1f64..100.0,
            qx in 0.0f64..10.0,
            log_r in -8.0f64..-2.0,
            horizon in 0.5f64..3.0,
        ) {
            let c = PreviewConfig { qe, r: 10f64.powf(log_r), horizon, ..PreviewConfig::new(dt, z) }
                .with_qx_scalar(qx);
            let g = PreviewGains::new(&c).expect("gains");
            prop_assert!(g.residual() < RESIDUAL_TOL, "residual {:e}", g.residual());
            prop_assert!(g.spectral_radius() < 1.0);
        }
    }

    /// The weights' admissible range (`PreviewConfig::WEIGHT_RATIO`) is where the solver is
    /// tested: at both ends of `qe / r` and at the top of `|Qx| / r`, over the sampling times
    /// and CoM heights of humanoids, the residual is within the tests' tolerance and the
    /// closed loop stable; just beyond, the configuration is refused with a message that names
    /// the ratio and its range.
    #[test]
    fn weight_ratio_range_is_solved_at_its_ends_and_refused_beyond() {
        let (low, high) = PreviewConfig::WEIGHT_RATIO;
        for &dt in &[0.002, 0.01, 0.03] {
            for &z in &[0.3, 0.8, 1.5] {
                for (qe, qx, r) in [
                    (high * 1e-6, 0.0, 1e-6),
                    (1.0, 0.0, 1.0 / low),
                    (1.0, high * 1e-6, 1e-6),
                ] {
                    let c = PreviewConfig {
                        qe,
                        r,
                        ..PreviewConfig::new(dt, z)
                    }
                    .with_qx_scalar(qx);
                    let g = PreviewGains::new(&c).expect("gains at the end of the range");
                    assert!(
                        g.residual() < RESIDUAL_TOL,
                        "{c:?}: residual {:e}",
                        g.residual()
                    );
                    assert!(
                        g.spectral_radius() < 1.0,
                        "{c:?}: rho {}",
                        g.spectral_radius()
                    );
                }
            }
        }
        for (qe, qx, r, name) in [
            (high * 1e-6 * 1.01, 0.0, 1e-6, "qe / r"),
            (1.0, 0.0, 1.01 / low, "qe / r"),
            (1.0, 1e300, 1e-6, "qx / r"),
        ] {
            let c = PreviewConfig {
                qe,
                r,
                ..PreviewConfig::new(0.01, 0.8)
            }
            .with_qx_scalar(qx);
            let e = c.validate().expect_err("beyond the range").to_string();
            assert!(e.starts_with(name) && e.contains("1e12"), "{e}");
        }
    }
}
