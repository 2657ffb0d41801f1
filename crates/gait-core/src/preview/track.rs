//! The preview controller over a whole known reference.

use super::{preview_window, CartState, PreviewError, PreviewGains, PreviewState};
use crate::SizeError;
use nalgebra::Vector4;

/// How the preview term `sum_j G_p(j) p_ref(k+j)` is evaluated over a whole reference
/// (held at its last value beyond its end).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PreviewSum {
    /// The finite window `j = 1..=N_L` of Kajita 2003, eq. (10): an FIR filter of the
    /// reference, `O(N_L)` per sample.
    #[default]
    Windowed,
    /// The infinite-horizon sum `j = 1..` by a backward recursion over the reference,
    /// `O(1)` per sample whatever the horizon. Since
    /// `G_p(j) = h^T M^{j-1} w` with `M = Ã_c^T`, `w = P Ĩ`, `h = -B̃/(R + B̃^T P B̃)`,
    /// the sum is `h^T s(k)` with `s(k) = w p_ref(k+1) + M s(k+1)`, started at the last
    /// sample from the closed-form geometric sum `s(N-1) = (I - M)^{-1} w p_ref(N-1)`.
    /// It differs from [`PreviewSum::Windowed`] by the gains beyond `N_L` only
    /// ([`PreviewGains::tail_abs_sum`]).
    Recursive,
    /// Kajita's finite window `j = 1..=N_L`, equal to [`PreviewSum::Windowed`] to round-off,
    /// by a backward recursion: `O(1)` per sample whatever the horizon. The window's vector
    /// `u(k) = sum_{j=1}^{N_L} M^{j-1} w p_ref(k+j)` (so that the sum is `h^T u(k)`) obeys
    ///
    /// ```text
    /// u(k) = w p_ref(k+1) + M u(k+1) - M^{N_L} w p_ref(k+1+N_L)
    /// ```
    ///
    /// (shift the window by one sample: the new sample enters with weight `w`, the others age
    /// by `M`, and the one `N_L + 1` ahead leaves with weight `M^{N_L} w`). It is the
    /// infinite-horizon vector minus its tail, `u(k) = s(k) - M^{N_L} s(k+N_L)`, without
    /// storing `s`. It starts at the last sample from `u(N-1) = sum_{j=1}^{N_L} M^{j-1} w
    /// p_ref(N-1)`, precomputed with `M^{N_L} w` in [`PreviewGains::new`]; beyond its end the
    /// reference is held at its last value, as for the windowed form.
    WindowedRecursive,
}

/// The backward recursion of [`PreviewSum::Recursive`] over a non-empty `reference`:
/// calls `write(k, sum_k)` for `k = N-1` down to 0.
#[inline]
fn recursive_sum(gains: &PreviewGains, reference: &[f64], mut write: impl FnMut(usize, f64)) {
    let Some((&last, _)) = reference.split_last() else {
        return;
    };
    let (h, w, m, s_constant) = gains.recursion();
    let mut s: Vector4<f64> = s_constant * last;
    let n = reference.len();
    write(n - 1, h.dot(&s.transpose()));
    for k in (0..n - 1).rev() {
        s = w * reference[k + 1] + m * s;
        write(k, h.dot(&s.transpose()));
    }
}

/// The backward recursion of [`PreviewSum::WindowedRecursive`] over a non-empty `reference`:
/// calls `write(k, sum_k)` for `k = N-1` down to 0.
#[inline]
fn windowed_recursive_sum(
    gains: &PreviewGains,
    reference: &[f64],
    mut write: impl FnMut(usize, f64),
) {
    let Some((&last, _)) = reference.split_last() else {
        return;
    };
    let (h, w, m, _) = gains.recursion();
    let (w_horizon, u_constant) = gains.window_recursion();
    let n_preview = gains.n_preview();
    let n = reference.len();
    let mut u: Vector4<f64> = u_constant * last;
    write(n - 1, h.dot(&u.transpose()));
    for k in (0..n - 1).rev() {
        let leaving = reference.get(k + 1 + n_preview).copied().unwrap_or(last);
        u = w * reference[k + 1] + m * u - w_horizon * leaving;
        write(k, h.dot(&u.transpose()));
    }
}

/// The preview term of sample `k` over Kajita's window of `reference` (the
/// [`PreviewSum::Windowed`] form, `O(N_L)`), the reference held at its last value beyond its
/// end. Reads `reference` from `k + 1` to `k + N_L` only (and nothing for an empty one).
#[inline]
pub(crate) fn windowed_preview(gains: &PreviewGains, reference: &[f64], k: usize) -> f64 {
    // The pad is the window's own last sample; `0` stands only for an empty reference.
    gains.windowed_sum(preview_window(reference, k), 0.0)
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<(), PreviewError> {
    Ok(SizeError::check(name, expected, got)?)
}

/// Writes the preview term `out[k] = sum_j G_p(j) p_ref(k+j)` for every sample of
/// `reference`, evaluated as `sum` says. For a per-sample loop with another model in it:
/// `state.step_feedforward(gains, out[k], e_k)`. Allocation-free.
///
/// # Errors
/// [`PreviewError::Size`] if `out.len() != reference.len()` or `reference` is empty.
pub fn preview_feedforward_into(
    gains: &PreviewGains,
    reference: &[f64],
    sum: PreviewSum,
    out: &mut [f64],
) -> Result<(), PreviewError> {
    check_len("out", reference.len(), out.len())?;
    if reference.is_empty() {
        return Err(SizeError {
            name: "reference",
            expected: 1,
            got: 0,
        }
        .into());
    }
    match sum {
        PreviewSum::Windowed => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = windowed_preview(gains, reference, k);
            }
        }
        PreviewSum::Recursive => recursive_sum(gains, reference, |k, f| out[k] = f),
        PreviewSum::WindowedRecursive => {
            windowed_recursive_sum(gains, reference, |k, f| out[k] = f)
        }
    }
    Ok(())
}

/// Runs the plain preview servo (error from the cart-table output, Kajita 2003) over the
/// whole `reference` from `initial`; `out[k]` receives sample `k`. Returns the state after
/// the last sample, from which a continuation may start. Allocation-free: the preview terms
/// of the recursive form are kept in `out[k].preview` between the two passes.
///
/// For a waist correction (paper eq. 14) pass the ZMP shift still needed
/// ([`zmp_shift_target_into`]) as `reference` and [`PreviewState::default`] as `initial`.
///
/// # Errors
/// [`PreviewError::Size`] if `out.len() != reference.len()` or `reference` is empty.
pub fn preview_track_into(
    gains: &PreviewGains,
    reference: &[f64],
    initial: PreviewState,
    sum: PreviewSum,
    out: &mut [CartState],
) -> Result<PreviewState, PreviewError> {
    check_len("out", reference.len(), out.len())?;
    if reference.is_empty() {
        return Err(SizeError {
            name: "reference",
            expected: 1,
            got: 0,
        }
        .into());
    }
    match sum {
        PreviewSum::Recursive => recursive_sum(gains, reference, |k, f| out[k].preview = f),
        PreviewSum::WindowedRecursive => {
            windowed_recursive_sum(gains, reference, |k, f| out[k].preview = f)
        }
        PreviewSum::Windowed => {}
    }
    let mut state = initial;
    for (k, o) in out.iter_mut().enumerate() {
        let preview = match sum {
            PreviewSum::Windowed => windowed_preview(gains, reference, k),
            PreviewSum::Recursive | PreviewSum::WindowedRecursive => o.preview,
        };
        *o = state.step_tracking(gains, preview, reference[k]);
    }
    Ok(state)
}

/// The ZMP shift a waist correction must still produce (the reference of paper eq. 14):
/// `out[k] = zmp_ref[k] - zmp_achieved[k]`, with `zmp_achieved` the (multibody) ZMP of the
/// previous pass. This is minus the previous pass's error in Kajita's sign convention.
///
/// # Errors
/// [`PreviewError::Size`] if the three lengths differ.
pub fn zmp_shift_target_into(
    zmp_ref: &[f64],
    zmp_achieved: &[f64],
    out: &mut [f64],
) -> Result<(), PreviewError> {
    check_len("zmp_achieved", zmp_ref.len(), zmp_achieved.len())?;
    check_len("out", zmp_ref.len(), out.len())?;
    for ((o, r), a) in out.iter_mut().zip(zmp_ref).zip(zmp_achieved) {
        *o = r - a;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preview::PreviewConfig;

    /// A seeded walk-like reference: steps of random length and size, filtered a little.
    fn reference(n: usize, seed: u64) -> Vec<f64> {
        let mut state = seed | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = Vec::with_capacity(n);
        let (mut level, mut left) = (0.0, 0usize);
        while out.len() < n {
            if left == 0 {
                level += 0.3 * (next() - 0.5);
                left = 1 + (next() * 80.0) as usize;
            }
            out.push(level + 0.01 * next());
            left -= 1;
        }
        out
    }

    /// The windowed recursion equals the FIR window to 1e-10 at the default horizon and at
    /// short, long and odd ones, and on references shorter than the window.
    #[test]
    fn windowed_recursive_equals_windowed() {
        for (dt, horizon) in [
            (0.01, 1.6),
            (0.005, 1.6),
            (0.01, 0.4),
            (0.01, 3.2),
            (0.02, 0.05),
        ] {
            let gains = PreviewGains::new(&PreviewConfig {
                dt,
                horizon,
                ..PreviewConfig::default()
            })
            .expect("gains");
            for (len, seed) in [(2000, 3), (37, 5), (1, 7), (gains.n_preview() + 1, 9)] {
                let r = reference(len, seed);
                let (mut fw, mut fr) = (vec![0.0; len], vec![0.0; len]);
                preview_feedforward_into(&gains, &r, PreviewSum::Windowed, &mut fw).expect("w");
                preview_feedforward_into(&gains, &r, PreviewSum::WindowedRecursive, &mut fr)
                    .expect("wr");
                let scale = fw.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                for (k, (a, b)) in fw.iter().zip(&fr).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-10 * scale,
                        "dt {dt} horizon {horizon} len {len} k {k}: {a} vs {b}"
                    );
                }
                let start = PreviewState::at_rest(&gains, r[0], PreviewSum::Windowed);
                let mut tw = vec![CartState::default(); len];
                let mut tr = vec![CartState::default(); len];
                preview_track_into(&gains, &r, start, PreviewSum::Windowed, &mut tw).expect("w");
                preview_track_into(&gains, &r, start, PreviewSum::WindowedRecursive, &mut tr)
                    .expect("wr");
                for (a, b) in tw.iter().zip(&tr) {
                    assert!((a.x - b.x).amax() <= 1e-10 * scale.max(a.x.amax()));
                }
            }
        }
    }

    /// The two recursions differ (the gains' tail): the windowed one is not the infinite sum.
    #[test]
    fn windowed_recursive_differs_from_infinite_horizon() {
        let gains = PreviewGains::new(&PreviewConfig {
            dt: 0.01,
            horizon: 0.4,
            ..PreviewConfig::default()
        })
        .expect("gains");
        let r = reference(500, 11);
        let (mut fi, mut fr) = (vec![0.0; 500], vec![0.0; 500]);
        preview_feedforward_into(&gains, &r, PreviewSum::Recursive, &mut fi).expect("r");
        preview_feedforward_into(&gains, &r, PreviewSum::WindowedRecursive, &mut fr).expect("wr");
        let gap = fi
            .iter()
            .zip(&fr)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(gap > 1e-6, "gap {gap}");
    }
}
