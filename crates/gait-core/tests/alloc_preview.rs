//! The preview hot paths allocate nothing after construction: a counting global allocator
//! counts allocation *calls* (alloc, alloc_zeroed, realloc) on the current thread, and every
//! hot path is checked on its first call and on repeated calls. Run in debug and release.

use gait_core::preview::{
    preview_feedforward_into, preview_track_into, preview_window, zmp_shift_target_into, CartState,
    PreviewConfig, PreviewGains, PreviewState, PreviewSum,
};
mod counting_alloc;

use counting_alloc::allocations;

#[test]
fn counter_counts() {
    let (n, v) = allocations(|| vec![1u8; 16]);
    assert_eq!((n, v.len()), (1, 16));
}

#[test]
fn preview_hot_paths_allocate_nothing() {
    let (n_new, gains) = allocations(|| PreviewGains::new(&PreviewConfig::default()));
    let gains = gains.expect("gains");
    assert!(n_new > 0, "construction allocates the preview gains");

    let n = 2000;
    let reference: Vec<f64> = (0..n)
        .map(|k| if (k / 160) % 2 == 0 { 0.095 } else { -0.095 })
        .collect();
    let mut out = vec![CartState::default(); n];
    let mut ff = vec![0.0; n];
    let mut target = vec![0.0; n];
    let achieved = vec![0.01; n];

    for round in 0..3 {
        for sum in [PreviewSum::Windowed, PreviewSum::Recursive] {
            let (a, r) = allocations(|| {
                preview_track_into(&gains, &reference, PreviewState::default(), sum, &mut out)
            });
            r.expect("track");
            assert_eq!(a, 0, "preview_track_into {sum:?}, round {round}");

            let (a, r) = allocations(|| preview_feedforward_into(&gains, &reference, sum, &mut ff));
            r.expect("feedforward");
            assert_eq!(a, 0, "preview_feedforward_into {sum:?}, round {round}");
        }

        let (a, r) = allocations(|| zmp_shift_target_into(&reference, &achieved, &mut target));
        r.expect("target");
        assert_eq!(a, 0, "zmp_shift_target_into, round {round}");

        let (a, acc) = allocations(|| {
            let mut s = PreviewState::at_rest(&gains, 0.0, PreviewSum::Windowed);
            let mut acc = 0.0;
            for k in 0..n {
                let w = preview_window(&reference, k);
                let e = s.zmp(&gains) - reference[k];
                let o1 = s.step(&gains, w, e).expect("step");
                let o2 = s
                    .step_measured(&gains, w, reference[k], o1.zmp)
                    .expect("step");
                let o3 = s.step_cart_table(&gains, w, reference[k]).expect("step");
                let o4 = s.step_feedforward(&gains, ff[k], 0.0);
                acc += o1.jerk + o2.jerk + o3.jerk + o4.jerk;
            }
            acc
        });
        assert!(acc.is_finite());
        assert_eq!(a, 0, "PreviewState steps, round {round}");

        // Error paths are allocation-free too (Copy errors).
        let (a, r) = allocations(|| PreviewState::default().step(&gains, &[], 0.0));
        assert!(r.is_err());
        assert_eq!(a, 0, "step error path, round {round}");
    }
}
