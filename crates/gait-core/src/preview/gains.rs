//! The gains of the preview controller, computed once from a [`PreviewConfig`].

use super::riccati::solve_dare;
use super::{CartTable, PreviewConfig, PreviewError};
use nalgebra::{Matrix4, RowVector3, RowVector4, Schur, Vector4};

/// Gains of Kajita's preview servo (Kajita 2003, eqs. (9)-(11)), with everything the
/// controller needs at run time. Immutable after construction; one value may serve any
/// number of [`super::PreviewState`]s (it is `Sync`).
///
/// # The augmented system
/// With the servo error `e(k) = p(k) - p_ref(k)` and increments `Δx(k) = x(k) - x(k-1)`,
/// `Δu(k) = u(k) - u(k-1)`, the state `X(k) = [e(k), Δx(k)^T]^T` obeys
/// `X(k+1) = Ã X(k) + B̃ Δu(k) - Ĩ Δp_ref(k+1)` with
///
/// ```text
/// Ã = [ 1  C A ]   B̃ = [ C B ]   Ĩ = [1 0 0 0]^T   Q̃ = [ Qe  0  ]
///     [ 0   A  ]        [  B  ]                         [ 0   Qx ]
/// ```
///
/// and the cost `sum X^T Q̃ X + R Δu^2`. `P` solves the DARE of `(Ã, B̃, Q̃, R)` and
///
/// ```text
/// [G_i, G_x] = (R + B̃^T P B̃)^{-1} B̃^T P Ã
/// G_p(j)     = -(R + B̃^T P B̃)^{-1} B̃^T (Ã_c^T)^{j-1} P Ĩ,   Ã_c = Ã - B̃ [G_i, G_x]
/// ```
///
/// so `G_p(1) = -G_i` (Kajita 2003, eq. (11)). [`PreviewGains::augmented_system`] returns
/// exactly `(Ã, B̃, Q̃, R)` for a cross-check against an independent DARE solver.
#[derive(Debug, Clone)]
pub struct PreviewGains {
    config: PreviewConfig,
    model: CartTable,
    a_aug: Matrix4<f64>,
    b_aug: Vector4<f64>,
    q_aug: Matrix4<f64>,
    p: Matrix4<f64>,
    residual: f64,
    iterations: usize,
    g_i: f64,
    g_x: RowVector3<f64>,
    closed_loop: Matrix4<f64>,
    spectral_radius: f64,
    /// `G_p(1..=N_L)`, index 0 holds `G_p(1)`.
    g_p: Vec<f64>,
    /// `g_p_suffix[m] = sum_{j >= m} g_p[j]` for `m` in `0..=N_L`: the weight of a reference
    /// held constant from window index `m` on (used to pad short windows).
    g_p_suffix: Vec<f64>,
    /// Backward recursion of the infinite-horizon preview sum (see [`super::PreviewSum`]):
    /// `f = h^T s`, `s(k) = w r(k+1) + M s(k+1)`, `M = Ã_c^T`, `w = P Ĩ`,
    /// `h = -B̃ / (R + B̃^T P B̃)`.
    rec_h: RowVector4<f64>,
    rec_w: Vector4<f64>,
    rec_m: Matrix4<f64>,
    /// `(I - M)^{-1} w`: `s` for a reference held constant at 1 forever.
    rec_s_constant: Vector4<f64>,
    /// `M^{N_L} w`: the weight with which a reference sample leaves the window (see
    /// [`super::PreviewSum::WindowedRecursive`]).
    rec_w_horizon: Vector4<f64>,
    /// `sum_{j=1}^{N_L} M^{j-1} w`: the window's vector for a reference constant at 1.
    rec_window_constant: Vector4<f64>,
    /// `sum_{j > N_L} |G_p(j)|`, by the geometric recursion until it is below round-off.
    tail_abs_sum: f64,
}

impl PreviewGains {
    /// Validates `config`, solves the Riccati equation and computes every gain. Allocates
    /// the `N_L` preview gains (twice: the gains and their suffix sums).
    pub fn new(config: &PreviewConfig) -> Result<Self, PreviewError> {
        let n_preview = config.validate()?;
        let model = CartTable::new(config.dt, config.com_height, config.gravity);

        let ca = model.c * model.a;
        let cb = model.c.dot(&model.b.transpose());
        let mut a_aug = Matrix4::zeros();
        a_aug[(0, 0)] = 1.0;
        a_aug.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
        a_aug.fixed_view_mut::<3, 3>(1, 1).copy_from(&model.a);
        let b_aug = Vector4::new(cb, model.b[0], model.b[1], model.b[2]);
        let mut q_aug = Matrix4::zeros();
        q_aug[(0, 0)] = config.qe;
        // Symmetrised: `validate` accepted a Qx symmetric to round-off.
        q_aug
            .fixed_view_mut::<3, 3>(1, 1)
            .copy_from(&((config.qx + config.qx.transpose()) * 0.5));
        let r = config.r;

        let sol = solve_dare(&a_aug, &b_aug, &q_aug, r)?;
        let p = sol.p;

        let s = r + (b_aug.transpose() * p * b_aug)[(0, 0)];
        let k: RowVector4<f64> = (b_aug.transpose() * p * a_aug) / s;
        let g_i = k[0];
        let g_x = RowVector3::new(k[1], k[2], k[3]);
        let closed_loop = a_aug - b_aug * k;

        let spectral_radius = spectral_radius(&closed_loop);
        if spectral_radius.is_nan() || spectral_radius >= 1.0 {
            return Err(PreviewError::NotStabilizing { spectral_radius });
        }

        let rec_h: RowVector4<f64> = -b_aug.transpose() / s;
        let rec_w: Vector4<f64> = p.column(0).into_owned();
        let rec_m = closed_loop.transpose();

        let mut g_p = Vec::with_capacity(n_preview);
        let mut v = rec_w;
        let mut rec_window_constant = Vector4::zeros();
        for _ in 0..n_preview {
            g_p.push(rec_h.dot(&v.transpose()));
            rec_window_constant += v;
            v = rec_m * v;
        }
        let rec_w_horizon = v;
        let mut g_p_suffix = vec![0.0; n_preview + 1];
        for m in (0..n_preview).rev() {
            g_p_suffix[m] = g_p_suffix[m + 1] + g_p[m];
        }

        // The closed loop is stable, so I - M is invertible; the check is for round-off.
        let rec_s_constant = (Matrix4::identity() - rec_m)
            .lu()
            .solve(&rec_w)
            .ok_or(PreviewError::NotStabilizing { spectral_radius })?;

        // The tail decays like spectral_radius^j; sum it until it is negligible against
        // G_i, at most until the same number of samples again and a cap.
        let mut tail_abs_sum = 0.0;
        let tail_floor = f64::EPSILON * g_i.abs() * 1e-3;
        for _ in 0..1_000_000usize {
            let gp = rec_h.dot(&v.transpose());
            tail_abs_sum += gp.abs();
            if gp.abs() < tail_floor && v.norm() * rec_h.norm() < tail_floor {
                break;
            }
            v = rec_m * v;
        }

        Ok(Self {
            config: *config,
            model,
            a_aug,
            b_aug,
            q_aug,
            p,
            residual: sol.residual,
            iterations: sol.iterations,
            g_i,
            g_x,
            closed_loop,
            spectral_radius,
            g_p,
            g_p_suffix,
            rec_h,
            rec_w,
            rec_m,
            rec_s_constant,
            rec_w_horizon,
            rec_window_constant,
            tail_abs_sum,
        })
    }

    /// The configuration the gains were computed from.
    pub fn config(&self) -> &PreviewConfig {
        &self.config
    }

    /// The cart-table model.
    pub fn model(&self) -> &CartTable {
        &self.model
    }

    /// Number of preview samples `N_L = round(horizon / dt)`.
    pub fn n_preview(&self) -> usize {
        self.g_p.len()
    }

    /// Integral gain `G_i` (> 0 in Kajita's sign convention).
    pub fn g_i(&self) -> f64 {
        self.g_i
    }

    /// State-feedback gain `G_x` (1x3, on `[c, c', c'']`).
    pub fn g_x(&self) -> RowVector3<f64> {
        self.g_x
    }

    /// Preview gains; `g_p()[j - 1]` is `G_p(j)` for `j = 1..=N_L`.
    pub fn g_p(&self) -> &[f64] {
        &self.g_p
    }

    /// The stabilising solution `P` of the DARE of [`Self::augmented_system`].
    pub fn riccati(&self) -> Matrix4<f64> {
        self.p
    }

    /// Relative DARE residual of [`Self::riccati`] as defined by
    /// [`super::dare_residual`].
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// Doubling iterations the Riccati solver used.
    pub fn riccati_iterations(&self) -> usize {
        self.iterations
    }

    /// The augmented system `(Ã, B̃, Q̃, R)` whose DARE [`Self::riccati`] solves, in the
    /// convention of `scipy.linalg.solve_discrete_are(Ã, B̃, Q̃, R)`; see the type docs.
    pub fn augmented_system(&self) -> (Matrix4<f64>, Vector4<f64>, Matrix4<f64>, f64) {
        (self.a_aug, self.b_aug, self.q_aug, self.config.r)
    }

    /// The closed-loop matrix `Ã_c = Ã - B̃ [G_i, G_x]` of the augmented system.
    pub fn closed_loop(&self) -> Matrix4<f64> {
        self.closed_loop
    }

    /// Largest eigenvalue modulus of [`Self::closed_loop`] (< 1).
    pub fn spectral_radius(&self) -> f64 {
        self.spectral_radius
    }

    /// `sum_{j > N_L} |G_p(j)|`: the preview gains cut off by the finite horizon. At every
    /// sample, the recursive (infinite-horizon) and windowed preview sums of a reference
    /// differ by `sum_{j > N_L} G_p(j) p_ref(k + j)`, at most this times `max |p_ref|`.
    pub fn tail_abs_sum(&self) -> f64 {
        self.tail_abs_sum
    }

    /// `sum_{j=1}^{N_L} G_p(j)`.
    pub fn g_p_sum(&self) -> f64 {
        self.g_p_suffix.first().copied().unwrap_or(0.0)
    }

    /// `sum_{j=1}^{inf} G_p(j)`, in closed form.
    pub fn g_p_sum_infinite(&self) -> f64 {
        self.rec_h.dot(&self.rec_s_constant.transpose())
    }

    /// Windowed preview sum `sum_{j=1}^{N_L} G_p(j) r(j)` with `r(j) = window[j - 1]`, the
    /// window held at `pad` beyond its end (at its own last value if it is not empty).
    /// Entries beyond `N_L` are ignored.
    #[inline]
    pub(crate) fn windowed_sum(&self, window: &[f64], pad: f64) -> f64 {
        let m = window.len().min(self.g_p.len());
        let pad = window
            .get(..m)
            .and_then(|w| w.last())
            .copied()
            .unwrap_or(pad);
        let head: f64 = self.g_p[..m]
            .iter()
            .zip(&window[..m])
            .map(|(g, r)| g * r)
            .sum();
        head + pad * self.g_p_suffix[m]
    }

    /// Pieces of the backward recursion: `(h, w, M, (I - M)^{-1} w)`.
    #[inline]
    pub(crate) fn recursion(
        &self,
    ) -> (
        &RowVector4<f64>,
        &Vector4<f64>,
        &Matrix4<f64>,
        &Vector4<f64>,
    ) {
        (&self.rec_h, &self.rec_w, &self.rec_m, &self.rec_s_constant)
    }

    /// Pieces of the windowed recursion: `(M^{N_L} w, sum_{j=1}^{N_L} M^{j-1} w)`.
    #[inline]
    pub(crate) fn window_recursion(&self) -> (&Vector4<f64>, &Vector4<f64>) {
        (&self.rec_w_horizon, &self.rec_window_constant)
    }
}

/// Largest eigenvalue modulus (NaN if the Schur decomposition does not converge).
fn spectral_radius(m: &Matrix4<f64>) -> f64 {
    match Schur::try_new(*m, f64::EPSILON, 10_000) {
        Some(schur) => schur
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max),
        None => f64::NAN,
    }
}
