//! Rough timings of the whole-trajectory preview forms against the horizon. Ignored by
//! default (timings do not belong in pass/fail tests); run with
//! `cargo test -p gait-core --release --test preview_timing -- --ignored --nocapture`.
//! Proper benches belong in `benches/`.

mod preview {
    use gait_core::preview::{
        preview_track_into, CartState, PreviewConfig, PreviewGains, PreviewState, PreviewSum,
    };
    use std::hint::black_box;
    use std::time::Instant;

    #[test]
    #[ignore = "timing report, not a test"]
    fn cost_against_horizon() {
        for &dt in &[0.005, 0.01] {
            // A 10 s walk.
            let n = (10.0 / dt) as usize;
            let r: Vec<f64> = (0..n)
                .map(|k| {
                    if (((k as f64 * dt) / 0.8) as usize).is_multiple_of(2) {
                        0.095
                    } else {
                        -0.095
                    }
                })
                .collect();
            let mut out = vec![CartState::default(); n];
            for &horizon in &[0.4, 0.8, 1.6, 3.2] {
                let t0 = Instant::now();
                let g = PreviewGains::new(&PreviewConfig {
                    horizon,
                    ..PreviewConfig::new(dt, 0.8)
                })
                .expect("gains");
                let t_gains = t0.elapsed();
                for sum in [PreviewSum::Windowed, PreviewSum::Recursive] {
                    let reps = 50;
                    let t = Instant::now();
                    for _ in 0..reps {
                        preview_track_into(
                            &g,
                            black_box(&r),
                            PreviewState::default(),
                            sum,
                            &mut out,
                        )
                        .expect("track");
                        black_box(&out);
                    }
                    let per = t.elapsed() / reps;
                    println!(
                        "dt {dt} N {n} horizon {horizon} s (N_L {}): gains {:?}, {sum:?} track {:?} ({:.1} ns/sample)",
                        g.n_preview(),
                        t_gains,
                        per,
                        per.as_nanos() as f64 / n as f64
                    );
                }
            }
        }
    }
}
