//! The numerical route: damped Newton (Levenberg-Marquardt) on the pose error, used without
//! intersecting axes and to polish a closed-form solution that misses 1e-12.

use super::*;

/// The rotation vector (axis times angle) of the rotation matrix `r`, robust near the identity
/// (where nalgebra's `scaled_axis` can return NaN for a matrix a rounding error off
/// orthogonal) and near a half turn.
pub(crate) fn log3(r: &Mat3) -> Vec3 {
    let v = Vec3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let sin = v.norm();
    let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    if sin > 1e-8 {
        return v * (sin.atan2(cos) / sin);
    }
    if cos > 0.0 {
        // Near the identity: the first-order term is exact to O(angle^3).
        return v;
    }
    let angle = sin.atan2(cos);
    // Near a half turn: r + I = 2 axis axis^T; take its largest column.
    let b = r + Mat3::identity();
    let mut best = 0;
    for k in 1..3 {
        if b.column(k).norm_squared() > b.column(best).norm_squared() {
            best = k;
        }
    }
    let axis = b.column(best).normalize();
    let axis = if axis.dot(&v) < 0.0 { -axis } else { axis };
    axis * angle
}

impl LegChain {
    /// Pose error `(p_target - p, log(R_target R^T))`, base frame.
    pub(super) fn pose_error(target: &Pose3, pose: &Pose3) -> Vector6<f64> {
        let dp = target.translation.vector - pose.translation.vector;
        let dr = log3(&(target.rotation.matrix() * pose.rotation.matrix().transpose()));
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    /// Damped Newton (module doc) from `q` until the residual is below 1e-12. The first
    /// iteration is the verification of a closed-form start (one forward pass, no Jacobian
    /// unless it fails); the forward kinematics of the accepted `q` are returned with it.
    pub(super) fn newton(
        &self,
        target: &Pose3,
        start: &[Angle; 6],
        kin: &mut LegKinematics,
    ) -> Result<(), IkError> {
        const MAX_ITERATIONS: usize = 100;
        let mut residual = f64::INFINITY;
        let mut q = start.map(|a| a.value);
        for iteration in 0..MAX_ITERATIONS {
            if iteration == 0 {
                // The start's cosines and sines are known: no trigonometry.
                self.forward_angles(start, kin);
            } else {
                self.forward(&q, kin);
            }
            let e = Self::pose_error(target, &kin.sole);
            residual = e.norm();
            if residual < 1e-12 {
                return Ok(());
            }
            let jac = self.jacobian_of(kin);
            let lambda2 = 1e-12 + 1e-4 * residual * residual;
            let jt = jac.transpose();
            let h = jt * jac + Matrix6::identity() * lambda2;
            let Some(chol) = h.cholesky() else {
                break;
            };
            let dq = chol.solve(&(jt * e));
            for k in 0..6 {
                q[k] += dq[k];
            }
        }
        self.forward(&q, kin);
        let final_residual = Self::pose_error(target, &kin.sole).norm();
        if final_residual <= IK_TOLERANCE {
            Ok(())
        } else {
            Err(IkError::NotConverged {
                leg: self.side,
                residual: residual.min(final_residual),
            })
        }
    }
}
