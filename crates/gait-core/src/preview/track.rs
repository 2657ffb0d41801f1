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

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<(), PreviewError> {
    if expected == got {
        Ok(())
    } else {
        Err(SizeError {
            name,
            expected,
            got,
        }
        .into())
    }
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
    let Some(&last) = reference.last() else {
        return Err(SizeError {
            name: "reference",
            expected: 1,
            got: 0,
        }
        .into());
    };
    match sum {
        PreviewSum::Windowed => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = gains.windowed_sum(preview_window(reference, k), last);
            }
        }
        PreviewSum::Recursive => recursive_sum(gains, reference, |k, f| out[k] = f),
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
    let Some(&last) = reference.last() else {
        return Err(SizeError {
            name: "reference",
            expected: 1,
            got: 0,
        }
        .into());
    };
    if sum == PreviewSum::Recursive {
        recursive_sum(gains, reference, |k, f| out[k].preview = f);
    }
    let mut state = initial;
    let model = gains.model();
    for (k, o) in out.iter_mut().enumerate() {
        let preview = match sum {
            PreviewSum::Windowed => gains.windowed_sum(preview_window(reference, k), last),
            PreviewSum::Recursive => o.preview,
        };
        let e = model.zmp(&state.x) - reference[k];
        *o = state.step_feedforward(gains, preview, e);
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
