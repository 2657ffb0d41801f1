//! The general closed form: Paden-Kahan subproblems for a leg whose hip axes meet in one
//! point and ankle axes in another (steps 1 to 3 of the [module docs](super)).

use super::limits::LIMIT_ROUND_OFF;
use super::*;

/// The intersection points that make the closed form possible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Spherical {
    /// Hip point `H` in the base frame.
    pub(super) hip_in_base: Vec3,
    /// `H` in the frame of the hip's third body.
    pub(super) hip_in_b2: Vec3,
    /// Ankle point `A` in the knee body's frame.
    pub(super) ankle_in_b3: Vec3,
    /// `A` in the last (ankle roll) body's frame.
    pub(super) ankle_in_b5: Vec3,
    /// Constants of the closed form, derived from the above and the chain once.
    pub(super) pre: ClosedFormConstants,
}

/// Everything in the closed form that does not depend on the target, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ClosedFormConstants {
    /// `(C0, alpha, beta, rho)` of the knee equation.
    pub(super) knee: (f64, f64, f64, f64),
    /// `atan2(beta, alpha)`.
    pub(super) phi: f64,
    /// Its cosine and sine.
    pub(super) phi_cs: (f64, f64),
    /// The hip point in the knee's joint frame.
    pub(super) hip_in_knee_joint: Vec3,
    /// `last_from_sole^-1`.
    pub(super) sole_from_last: Pose3,
    /// Third hip axis in the first hip body's frame.
    pub(super) hip_w2: Vec3,
    /// A vector normal to `hip_w2`, turned by the third hip joint (subproblem 1).
    pub(super) hip_n: Vec3,
    /// The ankle's subproblem 2: axes `s4` and the ankle roll axis in the ankle pitch
    /// body's frame, `X5.R s5`.
    pub(super) ankle_pair: AxisPair,
    /// The hip's subproblem 2: axes `s0` and the second hip axis in the first hip body's
    /// frame, `X1.R s1`.
    pub(super) hip_pair: AxisPair,
    /// `hip_m^T hip_w2` and `hip_m^T hip_n` (`hip_m = X1.R X2.R`): the two vectors the hip
    /// step turns.
    pub(super) hip_m_w2: Vec3,
    pub(super) hip_m_n: Vec3,
}

/// Closest point to a set of lines (point, unit direction) and its largest distance to them.
pub(super) fn lines_meet(lines: &[(Vec3, Vec3)]) -> Option<(Vec3, f64)> {
    let mut m = Mat3::zeros();
    let mut b = Vec3::zeros();
    for (p, d) in lines {
        let proj = Mat3::identity() - d * d.transpose();
        m += proj;
        b += proj * p;
    }
    let x = m.try_inverse()? * b;
    let worst = lines
        .iter()
        .map(|(p, d)| {
            let r = x - p;
            (r - d * d.dot(&r)).norm()
        })
        .fold(0.0, f64::max);
    Some((x, worst))
}

/// Subproblem 1 as `(x, y)`, the angle being `atan2(y, x)`: `x` and `y` are the angle's cosine
/// and sine times the same positive length.
#[inline]
pub(super) fn subproblem1_xy(axis: &Vec3, p: &Vec3, q: &Vec3) -> (f64, f64) {
    let pp = p - axis * axis.dot(p);
    let qp = q - axis * axis.dot(q);
    (pp.dot(&qp), axis.dot(&pp.cross(&qp)))
}

/// An angle, its cosine and its sine from subproblem 1's `(x, y)`.
#[inline]
pub(super) fn angle_of((x, y): (f64, f64)) -> Angle {
    // |x|, |y| are products of lengths of a leg (about 1e-2 to 1 m^2): no overflow.
    let h = (x * x + y * y).sqrt();
    if h > 0.0 {
        let inv = 1.0 / h;
        Angle {
            value: y.atan2(x),
            cos: x * inv,
            sin: y * inv,
        }
    } else {
        Angle::of(0.0)
    }
}

/// The two axes of a subproblem 2 and what it needs of them alone, computed once per chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct AxisPair {
    pub(super) w1: Vec3,
    pub(super) w2: Vec3,
    /// `w1 . w2`.
    pub(super) c: f64,
    /// `1 / (1 - c^2)`.
    pub(super) inv_det: f64,
    /// `w1 x w2`.
    pub(super) n: Vec3,
    /// `|n|^2` and its inverse.
    pub(super) n2: f64,
    pub(super) inv_n2: f64,
}

impl AxisPair {
    pub(super) fn new(w1: Vec3, w2: Vec3) -> AxisPair {
        let c = w1.dot(&w2);
        let n = w1.cross(&w2);
        let n2 = n.norm_squared();
        AxisPair {
            w1,
            w2,
            c,
            inv_det: 1.0 / (1.0 - c * c),
            n,
            n2,
            inv_n2: 1.0 / n2,
        }
    }

    /// Subproblem 2 (Paden–Kahan): for `rot(w1, t1) rot(w2, t2) p = q` with unit axes through
    /// the origin, not parallel, the two points `z = rot(w2, t2) p = rot(w1, -t1) q` (possibly
    /// equal), or `Err(distance)` when none exists, `distance` the shortfall of the normal
    /// component. Each gives `t2 = subproblem1(w2, p, z)` and `t1 = subproblem1(w1, z, q)`.
    #[inline]
    pub(super) fn points(&self, p: &Vec3, q: &Vec3) -> Result<[Vec3; 2], f64> {
        let c = self.c;
        let (w1q, w2p) = (self.w1.dot(q), self.w2.dot(p));
        let alpha = (w1q - c * w2p) * self.inv_det;
        let beta = (w2p - c * w1q) * self.inv_det;
        let p2 = p.norm_squared();
        let g2 = (p2 - alpha * alpha - beta * beta - 2.0 * alpha * beta * c) * self.inv_n2;
        let g = if g2 >= 0.0 {
            g2.sqrt()
        } else if g2 > -1e-12 * p2.max(1e-300) {
            0.0
        } else {
            return Err((-g2 * self.n2).sqrt());
        };
        let z0 = self.w1 * alpha + self.w2 * beta;
        Ok([z0 + self.n * g, z0 - self.n * g])
    }
}

impl LegChain {
    /// The hip and ankle intersection points, when the axes meet.
    pub(super) fn find_spherical(&self) -> Option<Spherical> {
        const TOL: f64 = 1e-9;
        let x = &self.placements;
        let line = |t: &Pose3, k: usize| (t.translation.vector, t.rotation * self.axes[k]);
        let t0 = x[0];
        let t1 = t0 * x[1];
        let t2 = t1 * x[2];
        let (hip_in_base, err) = lines_meet(&[line(&t0, 0), line(&t1, 1), line(&t2, 2)])?;
        if err > TOL {
            return None;
        }
        let t4 = x[4];
        let t5 = t4 * x[5];
        let (ankle_in_b3, err) = lines_meet(&[line(&t4, 4), line(&t5, 5)])?;
        if err > TOL {
            return None;
        }
        let hip_in_b2 = t2.inverse_transform_point(&hip_in_base.into()).coords;
        let ankle_in_b5 = t5.inverse_transform_point(&ankle_in_b3.into()).coords;
        // The knee must change the hip-ankle distance.
        let knee = self.knee_coefficients(&hip_in_b2, &ankle_in_b3);
        if knee.3 < TOL {
            return None;
        }
        let phi = knee.2.atan2(knee.1);
        let hip_m = x[1].rotation.matrix() * x[2].rotation.matrix();
        let hip_w2 = hip_m * self.axes[2];
        let n = hip_w2.cross(&Vec3::x());
        let hip_n = if n.norm_squared() < 1e-6 {
            hip_w2.cross(&Vec3::y())
        } else {
            n
        };
        Some(Spherical {
            hip_in_base,
            hip_in_b2,
            ankle_in_b3,
            ankle_in_b5,
            pre: ClosedFormConstants {
                knee,
                phi,
                phi_cs: (phi.cos(), phi.sin()),
                hip_in_knee_joint: x[3].inverse_transform_point(&hip_in_b2.into()).coords,
                sole_from_last: self.last_from_sole.inverse(),
                hip_w2,
                hip_n,
                ankle_pair: AxisPair::new(self.axes[4], x[5].rotation * self.axes[5]),
                hip_pair: AxisPair::new(self.axes[0], x[1].rotation * self.axes[1]),
                hip_m_w2: hip_m.transpose() * hip_w2,
                hip_m_n: hip_m.transpose() * hip_n,
            },
        })
    }

    /// `(C0, alpha, beta, rho)` of the knee equation (module doc).
    pub(super) fn knee_coefficients(
        &self,
        hip_in_b2: &Vec3,
        ankle_in_b3: &Vec3,
    ) -> (f64, f64, f64, f64) {
        let s = self.axes[3];
        let u = *ankle_in_b3;
        let w = self.placements[3]
            .inverse_transform_point(&(*hip_in_b2).into())
            .coords;
        let (sw, su) = (s.dot(&w), s.dot(&u));
        let c0 = u.norm_squared() + w.norm_squared() - 2.0 * sw * su;
        let alpha = w.dot(&u) - sw * su;
        let beta = w.dot(&s.cross(&u));
        (c0, alpha, beta, alpha.hypot(beta))
    }

    /// The two knee angles that put the hip and ankle points `dist` apart (module doc, step 1),
    /// or [`IkError::Unreachable`].
    pub(super) fn knees(&self, sph: &Spherical, dist: f64) -> Result<[Angle; 2], IkError> {
        let (side, pre) = (self.side, &sph.pre);
        let (c0, _, _, rho) = pre.knee;
        let ratio = (c0 - dist * dist) / (2.0 * rho);
        let ratio = if ratio.abs() > 1.0 {
            if ratio.abs() - 1.0 > 1e-12 {
                let distance = if ratio < 0.0 {
                    dist - (c0 + 2.0 * rho).sqrt()
                } else {
                    (c0 - 2.0 * rho).max(0.0).sqrt() - dist
                };
                return Err(IkError::Unreachable {
                    leg: side,
                    distance,
                });
            }
            ratio.signum()
        } else {
            ratio
        };
        let half = ratio.acos();
        // cos and sin of the two knee angles `phi ± half` by the angle sum.
        let (ch, sh) = (ratio, (1.0 - ratio * ratio).max(0.0).sqrt());
        let (cp, sp) = pre.phi_cs;
        Ok([
            Angle {
                value: pre.phi + half,
                cos: cp * ch - sp * sh,
                sin: sp * ch + cp * sh,
            },
            Angle {
                value: pre.phi - half,
                cos: cp * ch + sp * sh,
                sin: sp * ch - cp * sh,
            },
        ])
    }

    /// The closed-form solution nearest `seed` within the limits (module doc).
    ///
    /// With `prune`, a knee, ankle or first or second hip angle beyond its limits (by more
    /// than round-off) cuts its branch short: no candidate below it can be within the limits, so the best one is
    /// the same as the full search's. Returns `Ok(None)` when the pruned search found nothing
    /// within the limits; the full search (`prune == false`) then returns the error.
    pub(super) fn closed_form(
        &self,
        sph: &Spherical,
        base_from_sole: &Pose3,
        seed: &[f64; 6],
        prune: bool,
    ) -> Result<Option<[Angle; 6]>, IkError> {
        let side = self.side;
        let x = &self.placements;
        let s = &self.axes;
        let pre = &sph.pre;
        // Beyond joint k's limits by more than round-off, whatever turn is added.
        let out_of_limits =
            |k: usize, value: f64| self.violation(k, self.wrapped(k, value)) > LIMIT_ROUND_OFF;
        let base_from_b5 = base_from_sole * pre.sole_from_last;
        let ankle_in_base = base_from_b5 * nalgebra::Point3::from(sph.ankle_in_b5);
        let dist = (ankle_in_base.coords - sph.hip_in_base).norm();

        // 1. Knee.
        let knees = self.knees(sph, dist)?;
        // A candidate whose angle has a negative cosine is beyond limits inside (-pi/2, pi/2):
        // pruned before its atan2 (exact: such an angle is pi/2 or more from zero).
        let behind = |k: usize, (x, _): (f64, f64)| prune && self.half_plane[k] && x < 0.0;

        // Hip point relative to the ankle, in the last body's frame, from the target.
        let hip_in_b5 = base_from_b5
            .inverse_transform_point(&sph.hip_in_base.into())
            .coords;
        let r5 = hip_in_b5 - sph.ankle_in_b5;
        let r5_in_b4 = x[5].rotation * r5;
        let base_r_b5 = base_from_b5.rotation.matrix();
        let (hip_w1, hip_w2) = (&pre.hip_pair.w2, &pre.hip_w2);

        let mut best: Option<([Angle; 6], f64)> = None;
        let mut least_bad: Option<([f64; 6], f64)> = None;
        let mut unreachable = f64::INFINITY;
        for &a3 in &knees {
            if prune && out_of_limits(3, a3.value) {
                continue;
            }
            let r3_rot = self.joint_rotation(3, &a3);
            // 2. Ankle: rot(s4, q4) X5.R rot(s5, q5) r5 = X4.R^T r3.
            let r3 = r3_rot.transpose() * pre.hip_in_knee_joint - sph.ankle_in_b3;
            let target4 = x[4].rotation.inverse() * r3;
            let zs = match pre.ankle_pair.points(&r5_in_b4, &target4) {
                Ok(z) => z,
                Err(d) => {
                    unreachable = unreachable.min(d);
                    continue;
                }
            };
            let upper_lower_leg = self.after_placement(4, &self.placement_times(3, &r3_rot));
            for z in &zs {
                // Subproblem 2's angles: rot(s4, q4) z = target, rot(w2, q5) r5 = z.
                let xy5 = subproblem1_xy(&pre.ankle_pair.w2, &r5_in_b4, z);
                let xy4 = subproblem1_xy(&s[4], z, &target4);
                if behind(5, xy5) || behind(4, xy4) {
                    continue;
                }
                let (a4, a5) = (angle_of(xy4), angle_of(xy5));
                if prune && (out_of_limits(4, a4.value) || out_of_limits(5, a5.value)) {
                    continue;
                }
                // 3. Hip: base_R_b2 = base_R_b5 (X3.R R3 X4.R R4 X5.R R5)^T.
                let lower_leg = self.times_joint(
                    5,
                    &self.after_placement(5, &self.times_joint(4, &upper_lower_leg, &a4)),
                    &a5,
                );
                // k_rot = X0.R^T base_R_b2 hip_m^T is only ever applied to hip_w2 and hip_n.
                let k_rot = |v: &Vec3| {
                    let u = base_r_b5 * lower_leg.tr_mul(v);
                    match self.fast[0] {
                        FastJoint::Axis { .. } => u,
                        FastJoint::General => x[0].rotation.inverse_transform_vector(&u),
                    }
                };
                let target0 = k_rot(&pre.hip_m_w2);
                let hz = match pre.hip_pair.points(hip_w2, &target0) {
                    Ok(z) => z,
                    Err(d) => {
                        unreachable = unreachable.min(d);
                        continue;
                    }
                };
                for z in &hz {
                    let xy1 = subproblem1_xy(hip_w1, hip_w2, z);
                    let xy0 = subproblem1_xy(&s[0], z, &target0);
                    if behind(1, xy1) || behind(0, xy0) {
                        continue;
                    }
                    let (a0, a1) = (angle_of(xy0), angle_of(xy1));
                    if prune && (out_of_limits(0, a0.value) || out_of_limits(1, a1.value)) {
                        continue;
                    }
                    // With the second hip joint frame unrotated, `hip_w1` is its own axis.
                    let r01 = match self.fast[1] {
                        FastJoint::Axis { .. } => {
                            self.times_joint(1, &self.joint_rotation(0, &a0), &a1)
                        }
                        FastJoint::General => {
                            self.joint_rotation(0, &a0) * axis_rotation_cs(hip_w1, a1.cos, a1.sin)
                        }
                    };
                    let n = pre.hip_n;
                    let a2 = angle_of(subproblem1_xy(
                        hip_w2,
                        &n,
                        &r01.tr_mul(&k_rot(&pre.hip_m_n)),
                    ));
                    let mut cand = [a0, a1, a2, a3, a4, a5];
                    let mut violation = 0.0;
                    let mut dist_seed = 0.0;
                    for k in 0..6 {
                        let v = self.wrapped(k, cand[k].value);
                        cand[k].value = v;
                        violation += self.violation(k, v);
                        dist_seed += (v - seed[k]).powi(2);
                    }
                    // Allow round-off at a limit; the Newton polish and final check settle it.
                    if violation <= LIMIT_ROUND_OFF {
                        for (k, c) in cand.iter_mut().enumerate() {
                            c.value = c.value.clamp(self.lower[k], self.upper[k]);
                        }
                        if best.is_none_or(|(_, d)| dist_seed < d) {
                            best = Some((cand, dist_seed));
                        }
                    } else if least_bad.is_none_or(|(_, v)| violation < v) {
                        least_bad = Some((cand.map(|c| c.value), violation));
                    }
                }
            }
        }
        if let Some((q, _)) = best {
            return Ok(Some(q));
        }
        if prune {
            return Ok(None);
        }
        if let Some((q, _)) = least_bad {
            // Name the joint with the largest violation.
            let mut worst = 0;
            let mut worst_v = 0.0;
            for k in 0..6 {
                let v = self.violation(k, q[k]);
                if v > worst_v {
                    worst_v = v;
                    worst = k;
                }
            }
            return Err(IkError::JointLimit {
                leg: side,
                joint: self.joints[worst],
                name: self.names[worst],
                value: q[worst],
                lower: self.lower[worst],
                upper: self.upper[worst],
            });
        }
        Err(IkError::Unreachable {
            leg: side,
            distance: unreachable,
        })
    }
}
