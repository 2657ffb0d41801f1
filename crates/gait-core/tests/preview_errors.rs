//! Bad input gives typed errors, never a panic.

// Inside `mod preview` so that `cargo test -p gait-core preview` selects these tests.
mod preview {
    use gait_core::preview::{
        preview_feedforward_into, preview_track_into, zmp_shift_target_into, CartState,
        PreviewConfig, PreviewError, PreviewGains, PreviewState, PreviewSum,
    };
    use gait_core::SizeError;
    use nalgebra::Matrix3;

    fn param_name(c: &PreviewConfig) -> &'static str {
        match PreviewGains::new(c) {
            Err(PreviewError::Parameter { name, .. }) => name,
            other => panic!("expected a parameter error for {c:?}, got {other:?}"),
        }
    }

    #[test]
    fn every_scalar_parameter_is_validated() {
        let base = PreviewConfig::default();
        type Setter = fn(&mut PreviewConfig, f64);
        let cases: [(&str, Setter, &[f64]); 7] = [
            (
                "dt",
                |c, v| c.dt = v,
                &[0.0, -0.005, f64::NAN, f64::INFINITY],
            ),
            (
                "com_height",
                |c, v| c.com_height = v,
                &[0.0, -0.8, f64::NAN, f64::INFINITY],
            ),
            (
                "gravity",
                |c, v| c.gravity = v,
                &[0.0, -9.81, f64::NAN, f64::NEG_INFINITY],
            ),
            ("r", |c, v| c.r = v, &[0.0, -1e-6, f64::NAN, f64::INFINITY]),
            ("qe", |c, v| c.qe = v, &[-1.0, f64::NAN, f64::INFINITY]),
            (
                "qx",
                |c, v| c.qx = Matrix3::identity() * v,
                &[-1.0, f64::NAN, f64::INFINITY],
            ),
            (
                "horizon",
                |c, v| c.horizon = v,
                &[0.0, -1.6, 0.002, f64::NAN, f64::INFINITY, 1e9],
            ),
        ];
        for (name, set, values) in cases {
            for &v in values {
                let mut c = base;
                set(&mut c, v);
                assert_eq!(param_name(&c), name, "{name} = {v}");
            }
        }
    }

    #[test]
    fn qx_must_be_symmetric_psd() {
        let mut c = PreviewConfig {
            qx: Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
            ..PreviewConfig::default()
        };
        assert_eq!(param_name(&c), "qx");
        c.qx = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, -1e-3, 1.0));
        assert_eq!(param_name(&c), "qx");
        // Semidefinite is fine.
        c.qx = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 0.0, 0.0));
        assert!(PreviewGains::new(&c).is_ok());
    }

    /// The message says what was wrong and what was expected.
    #[test]
    fn message_names_value_and_expectation() {
        let c = PreviewConfig {
            dt: -1.0,
            ..PreviewConfig::default()
        };
        let msg = PreviewGains::new(&c).expect_err("bad dt").to_string();
        assert!(msg.contains("dt = -1") && msg.contains("> 0"), "{msg}");
    }

    /// Qe = 0: the error integrator is not weighted, there is no stabilising solution (the
    /// closed loop keeps an eigenvalue at 1), also with Qx != 0. It is refused up front,
    /// naming qe, before the Riccati iteration (which reported a NaN residual or a spectral
    /// radius of 1 without naming the input).
    #[test]
    fn nothing_to_track_is_an_error() {
        for qx in [0.0, 1.0] {
            let c = PreviewConfig {
                qe: 0.0,
                ..PreviewConfig::default()
            }
            .with_qx_scalar(qx);
            let e = PreviewGains::new(&c).expect_err("qe = 0");
            assert!(
                matches!(e, PreviewError::Parameter { name: "qe", .. }),
                "qx {qx}: {e:?}"
            );
            assert!(
                e.to_string().contains("qe = 0") && e.to_string().contains("> 0"),
                "{e}"
            );
        }
    }

    /// The preview-sample limit is stated in numbers, and it is the constant the check uses.
    #[test]
    fn a_huge_horizon_names_the_limit_in_numbers() {
        let c = PreviewConfig {
            horizon: 1e9,
            ..PreviewConfig::default()
        };
        let msg = PreviewGains::new(&c).expect_err("huge horizon").to_string();
        let limit = PreviewConfig::MAX_PREVIEW_SAMPLES.to_string();
        assert!(
            msg.contains("horizon = 1000000000") && msg.contains(&limit),
            "{msg}"
        );
    }

    #[test]
    fn sizes_are_checked() {
        let g = PreviewGains::new(&PreviewConfig::default()).expect("gains");
        let r = vec![0.0; 10];
        let mut out = vec![CartState::default(); 9];
        let err = preview_track_into(
            &g,
            &r,
            PreviewState::default(),
            PreviewSum::Windowed,
            &mut out,
        );
        assert_eq!(
            err,
            Err(PreviewError::Size(SizeError {
                name: "out",
                expected: 10,
                got: 9
            }))
        );
        let mut empty: Vec<CartState> = Vec::new();
        assert!(matches!(
            preview_track_into(
                &g,
                &[],
                PreviewState::default(),
                PreviewSum::Recursive,
                &mut empty
            ),
            Err(PreviewError::Size(SizeError {
                name: "reference",
                ..
            }))
        ));
        let mut ff = vec![0.0; 3];
        assert!(matches!(
            preview_feedforward_into(&g, &r, PreviewSum::Recursive, &mut ff),
            Err(PreviewError::Size(_))
        ));
        assert!(matches!(
            zmp_shift_target_into(&r, &r[..5], &mut ff),
            Err(PreviewError::Size(SizeError {
                name: "zmp_achieved",
                ..
            }))
        ));
        let mut s = PreviewState::default();
        assert!(matches!(
            s.step(&g, &[], 0.0),
            Err(PreviewError::Size(SizeError {
                name: "preview_window",
                ..
            }))
        ));
        // Unchanged by the failed step.
        assert_eq!(s, PreviewState::default());
    }
}
