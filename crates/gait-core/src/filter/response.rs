//! The robot's response model: how its multibody ZMP answers a waist motion.

use nalgebra::Vector3;

use super::{waist_reference, FilterError};
use crate::math::Vec3;
use crate::multibody::{
    whole_body_state, BodyReference, Model, WholeBody, WholeBodyData, WholeBodyReference,
};

/// The multibody ZMP's linear response to a waist motion, per horizontal axis `[x, y]`:
/// `Δp = gain (Δc - (height / g) Δc'')` for a waist shift `Δc` (with its acceleration).
///
/// The point-mass cart-table has `gain = 1` and `height = z`. In the robot only part of the
/// mass moves with the waist (the stance legs' links move less), so a static shift moves the
/// ZMP by less (`gain < 1`), while the upper body, which moves with the waist, sits above the
/// CoM, so an acceleration moves it by more (`height > z`). The correction passes (eq. 14)
/// preview with the cart-table of this height and divide their targets by `gain`: a quick
/// waist correction then moves the multibody ZMP by what the cart-table promised, which the
/// point-mass model overshoots where the error changes fast (right after a regeneration).
/// [`ResponseModel::measure`] measures it on the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseModel {
    /// Static gain per axis.
    pub gain: [f64; 2],
    /// Effective height per axis (m).
    pub height: [f64; 2],
}

impl ResponseModel {
    /// The point-mass cart-table at height `z`.
    pub fn point_mass(z: f64) -> Self {
        ResponseModel {
            gain: [1.0; 2],
            height: [z; 2],
        }
    }

    /// The predicted ZMP of cart state `x` on `axis`, under gravity `g`.
    #[inline]
    pub(super) fn zmp(&self, axis: usize, x: &Vector3<f64>, g: f64) -> f64 {
        self.gain[axis] * (x[0] - self.height[axis] / g * x[2])
    }

    /// Measures the robot's response about the standing posture with the soles at
    /// `left_sole` and `right_sole` (at rest), the waist at `waist_offset` from the CoM
    /// ([`super::DynamicsFilter::new`]), under gravity `gravity` (m/s^2). Allocates nothing
    /// beyond `wd`.
    ///
    /// With the waist at its nominal place over the CoM `c = 0`, a static shift `δ` of the
    /// waist moves the multibody ZMP (then the CoM's ground projection) by `gain δ`; a waist
    /// acceleration `a` from rest moves it by `-gain (height / g) a`. Both are measured with
    /// the whole-body state, by central differences of size 1 mm and 0.1 m/s^2, over which
    /// the response is linear to about 1e-6 (relative).
    ///
    /// # Errors
    /// [`FilterError::AtSample`] when the standing posture's whole-body state fails;
    /// [`FilterError::Parameter`] when a waist motion does not move the ZMP as a walking
    /// robot's must (a static gain above 0.1 and a positive height).
    #[allow(clippy::too_many_arguments)]
    pub fn measure(
        model: &Model,
        whole_body: &WholeBody,
        wd: &mut WholeBodyData,
        waist_offset: &Vec3,
        gravity: f64,
        left_sole: &BodyReference,
        right_sole: &BodyReference,
    ) -> Result<Self, FilterError> {
        let g = gravity;
        let mut zmp = |x: Vector3<f64>, y: Vector3<f64>| -> Result<[f64; 2], FilterError> {
            let refs = WholeBodyReference {
                waist: waist_reference(&x, &y, waist_offset),
                left_sole: *left_sole,
                right_sole: *right_sole,
            };
            wd.reset_seeds(whole_body);
            let state = whole_body_state(model, whole_body, wd, &refs).map_err(|error| {
                FilterError::AtSample {
                    pass: 0,
                    sample: 0,
                    time: 0.0,
                    error,
                }
            })?;
            Ok([state.zmp.point.x, state.zmp.point.y])
        };
        let (shift, accel) = (1e-3, 0.1);
        let mut response = ResponseModel::point_mass(0.0);
        for axis in 0..2 {
            let probe = |d: Vector3<f64>| {
                if axis == 0 {
                    (d, Vector3::zeros())
                } else {
                    (Vector3::zeros(), d)
                }
            };
            let (px, py) = probe(Vector3::new(shift, 0.0, 0.0));
            let (mx, my) = probe(Vector3::new(-shift, 0.0, 0.0));
            let gain = (zmp(px, py)?[axis] - zmp(mx, my)?[axis]) / (2.0 * shift);
            let (px, py) = probe(Vector3::new(0.0, 0.0, accel));
            let (mx, my) = probe(Vector3::new(0.0, 0.0, -accel));
            let slope = (zmp(px, py)?[axis] - zmp(mx, my)?[axis]) / (2.0 * accel);
            let height = -slope * g / gain;
            response.gain[axis] = gain;
            response.height[axis] = height;
        }
        response.validate()?;
        Ok(response)
    }

    /// A static gain above 0.1 and a positive, finite height on both axes: a waist motion
    /// must move the ZMP.
    pub(super) fn validate(&self) -> Result<(), FilterError> {
        for axis in 0..2 {
            let (gain, height) = (self.gain[axis], self.height[axis]);
            if !(gain.is_finite() && height.is_finite() && gain > 0.1 && height > 0.0) {
                return Err(FilterError::Parameter {
                    name: "response model (waist shift or acceleration response)",
                    value: if gain.is_finite() { height } else { gain },
                    expected: "a positive static gain and height: a waist motion must move the ZMP",
                });
            }
        }
        Ok(())
    }
}
