//! Tracking behaviour of the preview servo: integral action, a regular walk, anticipation,
//! windowed against recursive preview sums, and the two passes of the dynamics filter.

// Inside `mod preview` so that `cargo test -p gait-core preview` selects these tests.
mod preview {
    use gait_core::preview::{
        preview_feedforward_into, preview_track_into, preview_window, zmp_shift_target_into,
        CartState, PreviewConfig, PreviewGains, PreviewState, PreviewSum,
    };
    use nalgebra::Vector3;

    const DT: f64 = 0.005;

    fn gains() -> PreviewGains {
        PreviewGains::new(&PreviewConfig::new(DT, 0.8)).expect("gains")
    }

    fn samples(t: f64) -> usize {
        (t / DT).round() as usize
    }

    /// A regular walk on one axis: `standing` s at 0, then `steps` steps of
    /// `step_time` s each at `value(k)`, then `end_time` s at `end`. Returns the reference
    /// and the sample indices where it jumps.
    fn walk(
        steps: usize,
        step_time: f64,
        value: impl Fn(usize) -> f64,
        end: f64,
    ) -> (Vec<f64>, Vec<usize>) {
        // Longer than the 1.6 s horizon: a jump that is already inside the window at the
        // first sample enters it all at once and the start needs a violent transient (the
        // ZMP dips 87 mm at 2 samples with 1 s of standing).
        let standing = 2.0;
        let end_time = 3.0;
        let mut r = vec![0.0; samples(standing)];
        let mut jumps = vec![r.len()];
        for k in 0..steps {
            r.extend(std::iter::repeat_n(value(k), samples(step_time)));
            jumps.push(r.len());
        }
        r.extend(std::iter::repeat_n(end, samples(end_time)));
        (r, jumps)
    }

    const STEPS: usize = 12;
    const STEP_TIME: f64 = 0.8;

    fn lateral() -> (Vec<f64>, Vec<usize>) {
        walk(
            STEPS,
            STEP_TIME,
            |k| if k % 2 == 0 { 0.095 } else { -0.095 },
            0.0,
        )
    }

    fn forward() -> (Vec<f64>, Vec<usize>) {
        walk(
            STEPS,
            STEP_TIME,
            |k| 0.15 * k as f64,
            0.15 * (STEPS - 1) as f64,
        )
    }

    fn track(g: &PreviewGains, r: &[f64], sum: PreviewSum) -> Vec<CartState> {
        let mut out = vec![CartState::default(); r.len()];
        preview_track_into(g, r, PreviewState::default(), sum, &mut out).expect("track");
        out
    }

    /// Largest |zmp - ref| over samples at least `guard` samples away from every jump.
    fn error_away_from_jumps(out: &[CartState], r: &[f64], jumps: &[usize], guard: usize) -> f64 {
        out.iter()
            .zip(r)
            .enumerate()
            .filter(|(k, _)| jumps.iter().all(|&j| k.abs_diff(j) >= guard))
            .map(|(_, (o, r))| (o.zmp - r).abs())
            .fold(0.0, f64::max)
    }

    /// A ZMP step is tracked with zero steady-state error, also when the ZMP in the loop
    /// carries a constant bias the cart-table model does not know (the integral removes it).
    #[test]
    fn step_zero_steady_state_error() {
        let g = gains();
        let n = samples(6.0);
        let r: Vec<f64> = (0..n)
            .map(|k| if k < samples(1.0) { 0.0 } else { 0.1 })
            .collect();
        let out = track(&g, &r, PreviewSum::Windowed);
        let last = out[n - 1];
        assert!((last.zmp - 0.1).abs() < 1e-6, "zmp {}", last.zmp);
        assert!((last.x[0] - 0.1).abs() < 1e-6 && last.x[1].abs() < 1e-6);

        // Measured ZMP = cart-table ZMP + 2 cm bias.
        let bias = 0.02;
        let mut s = PreviewState::default();
        let mut zmp_measured = 0.0;
        for k in 0..n {
            zmp_measured = s.zmp(&g) + bias;
            s.step_measured(&g, preview_window(&r, k), r[k], zmp_measured)
                .expect("step");
        }
        assert!(
            (zmp_measured - 0.1).abs() < 1e-5,
            "biased loop: measured zmp {zmp_measured}"
        );
    }

    /// The CoM starts moving before the ZMP step (the preview works), and in the right
    /// direction; the cart-table ZMP first moves away (the non-minimum-phase dip).
    #[test]
    fn com_moves_before_zmp_step() {
        let g = gains();
        let t_step = 2.0;
        let r: Vec<f64> = (0..samples(5.0))
            .map(|k| if k < samples(t_step) { 0.0 } else { 0.1 })
            .collect();
        let out = track(&g, &r, PreviewSum::Windowed);
        let before = |dt: f64| out[samples(t_step - dt)];
        println!(
            "c at -0.5 s {:.2e}, -0.2 s {:.2e}, at step {:.4}",
            before(0.5).x[0],
            before(0.2).x[0],
            out[samples(t_step)].x[0]
        );
        assert!(before(0.2).x[0] > 0.005, "{:?}", before(0.2));
        assert!(before(0.2).x[1] > 0.0);
        assert!(out[samples(t_step)].x[0] > 0.02);
        let dip = out[..samples(t_step)]
            .iter()
            .map(|o| o.zmp)
            .fold(0.0, f64::min);
        assert!(dip < 0.0, "no dip: {dip}");
    }

    /// Alternating +-0.095 m lateral, +0.15 m forward every 0.8 s: the cart-table ZMP is
    /// within 3 mm of the reference 0.1 s after each jump, and settles at the end.
    #[test]
    fn regular_walk_tracks() {
        let g = gains();
        for (name, (r, jumps)) in [("lateral", lateral()), ("forward", forward())] {
            for sum in [PreviewSum::Windowed, PreviewSum::Recursive] {
                let out = track(&g, &r, sum);
                let guard = samples(0.1);
                let err = error_away_from_jumps(&out, &r, &jumps, guard);
                let all = error_away_from_jumps(&out, &r, &jumps, 0);
                let last = out[out.len() - 1];
                println!(
                    "{name} {sum:?}: max |zmp - ref| {:.2} mm beyond 0.1 s of a jump, {:.1} mm overall; final error {:.1e} m",
                    err * 1e3,
                    all * 1e3,
                    last.zmp - r[r.len() - 1]
                );
                assert!(err < 3e-3, "{name} {sum:?}: {err}");
                assert!((last.zmp - r[r.len() - 1]).abs() < 1e-4);
                assert!((last.x[0] - r[r.len() - 1]).abs() < 1e-4);
            }
        }
    }

    /// The recursive (infinite-horizon) and windowed (N_L-sample) preview sums differ by
    /// the truncated tail of the gains only: per sample, at most
    /// `tail_abs_sum * max |ref|` (plus round-off). At the default 1.6 s horizon the tail
    /// is ~0.4 % of `sum |G_p|` (exp(-sqrt(g/z) 1.6 s) = 3.7e-3), so the sums differ
    /// visibly (ZMP trajectories 2.6 mm apart); at 4 s it is ~1e-6 (1.4e-6 m apart).
    #[test]
    fn windowed_and_recursive_agree_up_to_tail() {
        for &horizon in &[1.6, 2.4, 4.0] {
            let g = PreviewGains::new(&PreviewConfig {
                horizon,
                ..PreviewConfig::new(DT, 0.8)
            })
            .expect("gains");
            let gp_abs: f64 = g.g_p().iter().map(|v| v.abs()).sum();
            for (name, (r, _)) in [("lateral", lateral()), ("forward", forward())] {
                let mut fw = vec![0.0; r.len()];
                let mut fr = vec![0.0; r.len()];
                preview_feedforward_into(&g, &r, PreviewSum::Windowed, &mut fw).expect("w");
                preview_feedforward_into(&g, &r, PreviewSum::Recursive, &mut fr).expect("r");
                let r_max = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let bound = g.tail_abs_sum() * r_max + 1e-12 * gp_abs * r_max;
                let diff = fw
                    .iter()
                    .zip(&fr)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                // The windowed sum itself, checked against the definition at a few samples.
                for &k in &[0, r.len() / 3, r.len() - 2, r.len() - 1] {
                    let direct: f64 = (1..=g.n_preview())
                        .map(|j| g.g_p()[j - 1] * r[(k + j).min(r.len() - 1)])
                        .sum();
                    assert!((direct - fw[k]).abs() <= 1e-12 * gp_abs * r_max.max(1e-3));
                }
                let tw = track(&g, &r, PreviewSum::Windowed);
                let tr = track(&g, &r, PreviewSum::Recursive);
                let dc = tw
                    .iter()
                    .zip(&tr)
                    .map(|(a, b)| (a.x[0] - b.x[0]).abs())
                    .fold(0.0, f64::max);
                let dz = tw
                    .iter()
                    .zip(&tr)
                    .map(|(a, b)| (a.zmp - b.zmp).abs())
                    .fold(0.0, f64::max);
                println!(
                    "horizon {horizon} s {name}: tail/sum|Gp| {:.2e}; preview term diff {diff:.3e} (bound {bound:.3e}); CoM diff {dc:.2e} m, ZMP diff {dz:.2e} m",
                    g.tail_abs_sum() / gp_abs
                );
                assert!(diff <= bound, "{horizon} {name}: {diff} > {bound}");
                // The trajectories differ by (tail / sum |G_p|) x (reference scale) x a
                // factor measured at 0.2 to 5 with scale = max |ref| + largest jump; allow
                // 20.
                let tol = 20.0 * g.tail_abs_sum() / gp_abs * (r_max + max_jump(&r));
                assert!(dz < tol && dc < tol, "{horizon} {name}: {dc} {dz} > {tol}");
            }
        }
    }

    fn max_jump(r: &[f64]) -> f64 {
        r.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    }

    /// `at_rest` starts a reference away from the origin without a transient: the jerk is 0
    /// while the reference stays put (windowed and recursive).
    #[test]
    fn at_rest_has_no_transient() {
        let g = gains();
        let r = vec![0.095; samples(3.0)];
        for sum in [PreviewSum::Windowed, PreviewSum::Recursive] {
            let mut out = vec![CartState::default(); r.len()];
            let init = PreviewState::at_rest(&g, 0.095, sum);
            preview_track_into(&g, &r, init, sum, &mut out).expect("track");
            let worst = out.iter().map(|o| o.jerk.abs()).fold(0.0, f64::max);
            let drift = out
                .iter()
                .map(|o| (o.x[0] - 0.095).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-9 && drift < 1e-12,
                "{sum:?}: jerk {worst} drift {drift}"
            );
        }
        // From the default state the same reference needs a transient.
        let out = track(&g, &r, PreviewSum::Windowed);
        assert!(out[0].jerk.abs() > 1.0);
    }

    /// The per-sample `step` reproduces `preview_track_into` exactly (windowed), and
    /// `step_feedforward` with recursive terms reproduces the recursive form.
    #[test]
    fn step_matches_track() {
        let g = gains();
        let (r, _) = lateral();
        for sum in [
            PreviewSum::Windowed,
            PreviewSum::Recursive,
            PreviewSum::WindowedRecursive,
        ] {
            let out = track(&g, &r, sum);
            let mut ff = vec![0.0; r.len()];
            preview_feedforward_into(&g, &r, sum, &mut ff).expect("ff");
            let mut s = PreviewState::default();
            for k in 0..r.len() {
                let o = match sum {
                    PreviewSum::Windowed => s
                        .step_cart_table(&g, preview_window(&r, k), r[k])
                        .expect("step"),
                    PreviewSum::Recursive | PreviewSum::WindowedRecursive => {
                        let e = s.zmp(&g) - r[k];
                        s.step_feedforward(&g, ff[k], e)
                    }
                };
                assert_eq!(o, out[k], "{sum:?} sample {k}");
            }
        }
    }

    /// A stand-in for the multibody ZMP: a taller cart plus a term in the CoM velocity (as
    /// swing-leg momentum would give), both unknown to the cart-table model and both zero
    /// while standing (a disturbance present from the first sample would put a signal in the
    /// first preview window of the correction pass, and a start from rest cannot follow it).
    fn zmp_other(x: &Vector3<f64>) -> f64 {
        x[0] - 0.9 / 9.81 * x[2] + 0.05 * x[1]
    }

    /// Centred moving average over `width` samples (the paper low-pass filters the ZMP
    /// reference, which also gives the transfer between the feet in double support).
    fn smooth(r: &[f64], width: usize) -> Vec<f64> {
        let h = width / 2;
        (0..r.len())
            .map(|k| {
                let lo = k.saturating_sub(h);
                let hi = (k + h + 1).min(r.len());
                r[lo..hi].iter().sum::<f64>() / (hi - lo) as f64
            })
            .collect()
    }

    /// The two passes of the dynamics filter (paper eqs. 13-14) with the stand-in model in
    /// the loop: pass 1 tracks with the other model's error, pass 2 previews the ZMP shift
    /// still needed and corrects the waist. Measured (max |zmp - ref|): plain cart-table
    /// pattern 18.8 mm, pass 1 29.1 mm (only the integral sees the other model, and it does
    /// not reject this periodic error: pass 1 is *not* better than the plain pattern here),
    /// pass 2 5.1 mm in the loop, 3.1 mm off-line. The correction pass must beat both.
    #[test]
    fn dynamics_filter_passes_reduce_error() {
        let g = gains();
        let r = smooth(&lateral().0, samples(0.2));
        let n = r.len();
        let max_err = |zmp: &[f64]| {
            zmp.iter()
                .zip(&r)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };

        // Pass 0: plain cart-table pattern, evaluated on the other model afterwards.
        let plain = track(&g, &r, PreviewSum::Windowed);
        let zmp0: Vec<f64> = plain.iter().map(|o| zmp_other(&o.x)).collect();

        // Pass 1 (eq. 13): the other model in the loop.
        let mut s = PreviewState::default();
        let mut x1 = vec![Vector3::zeros(); n];
        let mut zmp1 = vec![0.0; n];
        for k in 0..n {
            x1[k] = s.x;
            zmp1[k] = zmp_other(&s.x);
            s.step(&g, preview_window(&r, k), zmp1[k] - r[k])
                .expect("step");
        }

        // Pass 2 (eq. 14): preview the shift still needed, correct the waist, other model in
        // the loop.
        let mut target = vec![0.0; n];
        zmp_shift_target_into(&r, &zmp1, &mut target).expect("target");
        let mut d = PreviewState::default();
        let mut zmp2 = vec![0.0; n];
        for k in 0..n {
            zmp2[k] = zmp_other(&(x1[k] + d.x));
            let shift_achieved = zmp2[k] - zmp1[k];
            d.step(&g, preview_window(&target, k), shift_achieved - target[k])
                .expect("step");
        }

        // Off-line pass 2 (Kajita's dynamics filter): correction from the cart-table model.
        let mut corr = vec![CartState::default(); n];
        preview_track_into(
            &g,
            &target,
            PreviewState::default(),
            PreviewSum::Windowed,
            &mut corr,
        )
        .expect("track");
        let zmp2_offline: Vec<f64> = (0..n).map(|k| zmp_other(&(x1[k] + corr[k].x))).collect();

        let (e0, e1, e2, e2o) = (
            max_err(&zmp0),
            max_err(&zmp1),
            max_err(&zmp2),
            max_err(&zmp2_offline),
        );
        println!(
            "max ZMP error: plain {:.2} mm, pass 1 {:.2} mm, pass 2 {:.2} mm (off-line correction {:.2} mm)",
            e0 * 1e3,
            e1 * 1e3,
            e2 * 1e3,
            e2o * 1e3
        );
        let before = e0.min(e1);
        assert!(
            e2 < 0.5 * before && e2o < 0.5 * before,
            "{e0} {e1} {e2} {e2o}"
        );
    }
}
