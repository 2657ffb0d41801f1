//! The axis-aligned closed form (`LegChain::aligned_form`): the common humanoid leg solved by
//! components (one acos, five atan2), equal to the general route to round-off.

use super::general::{angle_of, Spherical};
use super::limits::LIMIT_ROUND_OFF;
use super::*;

impl LegChain {
    /// Whether the leg is axis-aligned (the `aligned` field).
    pub(super) fn is_aligned(&self) -> bool {
        const TOL: f64 = 1e-12;
        let axes_ok = self.fast.iter().zip([2, 0, 1, 1, 1, 0]).all(|(f, want)| {
            matches!(f, FastJoint::Axis { axis, sign } if *axis == want && *sign == 1.0)
        });
        let t = |k: usize| self.placements[k].translation.vector;
        let at_joint = [1, 2, 5].iter().all(|&k| t(k).norm() < TOL);
        let sagittal = t(3).y.abs() < TOL && t(4).y.abs() < TOL;
        let ankle_at_joint = self
            .spherical
            .as_ref()
            .is_some_and(|s| s.ankle_in_b5.norm() < 1e-9 && (s.hip_in_base - t(0)).norm() < 1e-9);
        axes_ok
            && at_joint
            && sagittal
            && ankle_at_joint
            && self.half_plane[1]
            && self.half_plane[5]
    }

    /// The closed form of an axis-aligned leg (the `aligned` field), by components
    /// instead of subproblems. With `u` the hip-to-ankle vector in the ankle roll
    /// body's frame, `R` that body's orientation, `d1`, `d2` the knee's and the ankle's offsets
    /// (in the sagittal plane) and `v(q3) = Ry(-q3) d1 + d2`: `Ry(q4) Rx(q5) u = v(q3)`, so the
    /// ankle roll zeroes `u`'s y component (the root with a positive cosine: the other is
    /// beyond the half-plane limits), the ankle pitch turns what is left onto `v(q3)`, and
    /// `Rz(q0) Rx(q1) Ry(q2) = R Rx(-q5) Ry(-(q3 + q4))` gives the hip (its roll with a
    /// positive cosine, likewise). Every angle is then the only one within the limits for its
    /// knee angle, so when exactly one knee angle is within the limits this is the general
    /// closed form's choice whatever the seed; otherwise (both knee angles, or any angle
    /// beyond its limits) `Ok(None)` hands over to [`LegChain::closed_form`].
    pub(super) fn aligned_form(
        &self,
        sph: &Spherical,
        base_from_sole: &Pose3,
    ) -> Result<Option<[Angle; 6]>, IkError> {
        let within = |k: usize, a: &mut Angle| {
            let v = self.wrapped(k, a.value);
            a.value = v.clamp(self.lower[k], self.upper[k]);
            self.violation(k, v) <= LIMIT_ROUND_OFF
        };
        let base_from_b5 = base_from_sole * sph.pre.sole_from_last;
        let r = base_from_b5.rotation.matrix();
        let u = r.tr_mul(&(base_from_b5.translation.vector - sph.hip_in_base));
        let mut knee = None;
        for mut a in self.knees(sph, u.norm())? {
            if within(3, &mut a) {
                if knee.is_some() {
                    return Ok(None);
                }
                knee = Some(a);
            }
        }
        let Some(a3) = knee else {
            return Ok(None);
        };
        let sign = if u.z < 0.0 { -1.0 } else { 1.0 };
        let a5 = angle_of((sign * u.z, sign * u.y));
        let (x, z) = (u.x, a5.sin * u.y + a5.cos * u.z);
        let (d1, d2) = (
            self.placements[3].translation.vector,
            self.placements[4].translation.vector,
        );
        let v = (
            a3.cos * d1.x - a3.sin * d1.z + d2.x,
            a3.sin * d1.x + a3.cos * d1.z + d2.z,
        );
        let a4 = angle_of((x * v.0 + z * v.1, z * v.0 - x * v.1));
        let (c34, s34) = (
            a3.cos * a4.cos - a3.sin * a4.sin,
            a3.sin * a4.cos + a3.cos * a4.sin,
        );
        let m = axis_right_multiply(1, c34, -s34, &axis_right_multiply(0, a5.cos, -a5.sin, r));
        let cb = m[(0, 1)].hypot(m[(1, 1)]);
        if cb < 1e-9 {
            return Ok(None);
        }
        let mut q = [
            angle_of((m[(1, 1)], -m[(0, 1)])),
            angle_of((cb, m[(2, 1)])),
            angle_of((m[(2, 2)], -m[(2, 0)])),
            a3,
            a4,
            a5,
        ];
        for k in [0, 1, 2, 4, 5] {
            if !within(k, &mut q[k]) {
                return Ok(None);
            }
        }
        Ok(Some(q))
    }
}

#[cfg(test)]
#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::{gaitbot, Rng};

    /// The axis-aligned closed form gives the general closed form's solution on the bundled
    /// humanoid and on a variant with TALOS's knee offset (2 cm forward of the hip-ankle line)
    /// and an ankle offset, for poses of random joint angles within the limits, seen from a
    /// random seed: every angle and its cosine and sine to 1e-12 (round-off of the two
    /// routes' different operations); it hands over (None) only where both knee angles are
    /// within the limits, so that the seed chooses.
    #[test]
    fn aligned_form_equals_the_general_closed_form() {
        let robot = gaitbot();
        let mut variant = robot.model().clone();
        for side in [Side::Left, Side::Right] {
            let joints = match side {
                Side::Left => robot.left_leg_joints(),
                Side::Right => robot.right_leg_joints(),
            };
            variant.parent_from_joint[joints[3] + 2]
                .translation
                .vector
                .x -= 0.02;
            variant.parent_from_joint[joints[4] + 2]
                .translation
                .vector
                .x += 0.01;
        }
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut worst = 0.0f64;
        for model in [robot.model(), &variant] {
            for side in [Side::Left, Side::Right] {
                let (joints, sole) = match side {
                    Side::Left => (robot.left_leg_joints(), robot.left_sole_frame()),
                    Side::Right => (robot.right_leg_joints(), robot.right_sole_frame()),
                };
                let chain = LegChain::new(model, side, joints, sole).expect("leg");
                assert!(chain.aligned, "{side:?} leg is axis-aligned");
                let sph = chain.spherical.as_ref().expect("spherical");
                let mut kin = LegKinematics::default();
                let mut handed_over = 0;
                for _ in 0..3000 {
                    let truth: [f64; 6] = std::array::from_fn(|k| {
                        rng.uniform(chain.lower[k] + 1e-3, chain.upper[k] - 1e-3)
                    });
                    let seed: [f64; 6] =
                        std::array::from_fn(|k| rng.uniform(chain.lower[k], chain.upper[k]));
                    chain.forward(&truth, &mut kin);
                    let target = chain.base_from_sole(&truth);
                    let general = chain
                        .closed_form(sph, &target, &seed, true)
                        .expect("reachable")
                        .expect("within the limits");
                    match chain.aligned_form(sph, &target).expect("reachable") {
                        Some(aligned) => {
                            for (a, g) in aligned.iter().zip(&general) {
                                worst = worst
                                    .max((a.value - g.value).abs())
                                    .max((a.cos - g.cos).abs())
                                    .max((a.sin - g.sin).abs());
                            }
                        }
                        None => {
                            // Only where both knee angles are within the limits (the seed
                            // chooses): the knee nearly straight.
                            let base_from_b5 = target * sph.pre.sole_from_last;
                            let dist = (base_from_b5.translation.vector - sph.hip_in_base).norm();
                            let both = chain.knees(sph, dist).expect("reachable").iter().all(|a| {
                                chain.violation(3, chain.wrapped(3, a.value)) <= LIMIT_ROUND_OFF
                            });
                            assert!(both, "{side:?}: handed over with one knee angle in limits");
                            handed_over += 1;
                        }
                    }
                }
                eprintln!("{side:?}: {handed_over} of 3000 poses with both knee angles in limits");
            }
        }
        assert!(worst < 1e-12, "largest difference {worst}");
    }
}
