//! The leg's bias acceleration `J' q'` (the general route of [`super::whole_body_state`]).

use super::super::ik::{LegChain, LegKinematics};
use super::solver::to_vector6;
use crate::math::Vec3;
use nalgebra::Vector6;

impl LegChain {
    /// `J' q'`: the sole's acceleration relative to the base with `q'' = 0` (rows: classical
    /// linear acceleration of the sole origin, angular acceleration; base coordinates). The
    /// leg's forward pass (see [`crate::multibody::kinematics`]) from a base at rest.
    pub fn bias_acceleration(&self, q: &[f64; 6], qd: &[f64; 6]) -> Vector6<f64> {
        let mut kin = LegKinematics::default();
        self.forward(q, &mut kin);
        self.bias_acceleration_of(&kin, qd)
    }

    /// [`LegChain::bias_acceleration`] from the leg's forward kinematics.
    pub(crate) fn bias_acceleration_of(&self, kin: &LegKinematics, qd: &[f64; 6]) -> Vector6<f64> {
        use super::super::kinematics::Motion;
        let mut vel = Motion::zero();
        let mut acc = Motion::zero();
        for (k, parent_from_body) in kin.local.iter().enumerate() {
            let s_qd = Motion {
                linear: Vec3::zeros(),
                angular: self.axis(k) * qd[k],
            };
            let vp = vel.to_child(parent_from_body);
            vel = Motion {
                linear: vp.linear,
                angular: vp.angular + s_qd.angular,
            };
            let ap = acc.to_child(parent_from_body);
            let bias = vel.cross(&s_qd);
            acc = Motion {
                linear: ap.linear + bias.linear,
                angular: ap.angular + bias.angular,
            };
        }
        let last_from_sole = self.last_from_sole();
        let vs = vel.to_child(last_from_sole);
        let as_ = acc.to_child(last_from_sole);
        let base_r_sole = kin.bodies[5].rotation * last_from_sole.rotation;
        let classical = as_.linear + vs.angular.cross(&vs.linear);
        to_vector6(&(base_r_sole * classical), &(base_r_sole * as_.angular))
    }
}
