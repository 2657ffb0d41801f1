//! Sagittal plane: from one apex to the next with the orbital energy (paper 3.2 A, 5.1 A).
//!
//! # Derivation (eqs. 5-7 and 15, corrected)
//! Let the CoM be at `(x0, v0)` relative to the current support point `p_i` and let the next
//! support point be `p_{i+1} = p_i + L`. The exchange happens at `x_acc` relative to `p_i`,
//! i.e. at `x_acc - L = -x_dec` relative to `p_{i+1}`. The orbital energy
//! `E = v^2/2 - x^2/(2k^2)` is constant about each support point and the velocity is continuous
//! at the exchange, so `E0 + x_acc^2/(2k^2) = E1 + (x_acc - L)^2/(2k^2)`, whence
//!
//! `x_acc = (2 k^2 (E1 - E0) + L^2) / (2L)`, `r = x_acc / L = k^2 (E1 - E0) / L^2 + 1/2`.
//!
//! With `E0 = v0^2/2 - x0^2/(2k^2)` and an apex `E1 = v1^2/2` this is eq. (15) with the factor
//! `z/g = k^2` (printed as `g/z`); at an apex start (`x0 = 0`) it is eq. (7).
//!
//! # Apex offset
//! The apex is where the CoM is slowest. With a point support the LIPM is slowest exactly over
//! its support point, so an apex `d` ahead of the foot with a non-zero velocity means the
//! support point (the ZMP) sits `d` ahead of the sole centre; the offset must stay inside the
//! sole. With a zero apex velocity the CoM turns around: the ZMP stays at the sole centre and the
//! turn-around point (speed zero, the slowest) is at `d`; the CoM approaches the foot from the
//! side `-sign(d)`, stops at `d` and leaves towards `sign(d)`. Zero velocity with zero offset
//! would take an infinite time and is rejected.

use super::lipm::Lipm;
use super::PlanError;

/// The apex of one step, relative to the step's foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApexSpec {
    /// World-`x` offset of the support point (ZMP) from the sole centre (m).
    pub pivot_shift: f64,
    /// Apex position relative to the support point (m): 0 over the support point, or the
    /// turn-around point.
    pub position: f64,
    /// Velocity at the apex (m/s).
    pub velocity: f64,
    /// Direction of travel (`+1` / `-1`) when the CoM arrives on this support.
    pub entry_dir: f64,
    /// Direction of travel when it leaves.
    pub exit_dir: f64,
}

impl ApexSpec {
    /// The apex of a command step: `velocity` at world offset `offset` from the foot; the
    /// support point must stay within `max_shift` of the sole centre.
    pub fn from_command(
        step: usize,
        velocity: f64,
        offset: f64,
        max_shift: f64,
    ) -> Result<Self, PlanError> {
        if velocity != 0.0 {
            if offset.abs() > max_shift {
                return Err(PlanError::StepParameter {
                    step,
                    name: "apex_offset",
                    value: offset,
                    range: crate::command::Interval::new(-max_shift, max_shift),
                    note: " (half the sole length, when the apex velocity is not zero)",
                });
            }
            let dir = velocity.signum();
            Ok(Self {
                pivot_shift: offset,
                position: 0.0,
                velocity,
                entry_dir: dir,
                exit_dir: dir,
            })
        } else if offset != 0.0 {
            Ok(Self::turn_around(0.0, offset))
        } else {
            Err(PlanError::ZeroApex { step })
        }
    }

    /// A turn-around at `position` relative to a support point shifted by `pivot_shift`: the
    /// CoM arrives from `-sign(position)`, stops, and leaves towards `sign(position)`.
    pub fn turn_around(pivot_shift: f64, position: f64) -> Self {
        let dir = position.signum();
        Self {
            pivot_shift,
            position,
            velocity: 0.0,
            entry_dir: -dir,
            exit_dir: dir,
        }
    }

    /// Orbital energy of the apex about its support point.
    pub fn energy(&self, lipm: &Lipm) -> f64 {
        lipm.orbital_energy(self.position, self.velocity)
    }
}

/// The motion from a state on one support to the apex of the next (one application of eq. 15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// Acceleration distance: exchange position relative to the current support point (m).
    pub x_acc: f64,
    /// Deceleration distance: next support point minus exchange position (m), `x_acc + x_dec = L`.
    pub x_dec: f64,
    /// The ratio `x_acc / L` of eqs. (5), (7), (15).
    pub r: f64,
    /// CoM velocity at the exchange (m/s).
    pub exchange_velocity: f64,
    /// Time from the initial state to the exchange (s), closed form.
    pub time_to_exchange: f64,
    /// Time from the exchange to the next apex (s), closed form.
    pub time_to_apex: f64,
}

/// Tolerance on `r` and on times at the boundary of the admissible range.
const TOL: f64 = 1e-12;

/// Plans the exchange from `(x0, v0)` (relative to the current support point) to the apex
/// `to` of the next support, whose support point lies `pivot_distance` ahead (signed, world
/// `x`). `exit_dir` is the direction the CoM leaves the current support in. Errors name `step`.
///
/// This takes any initial state, so it serves the start of a walk, apex-to-apex steps and the
/// regeneration from a moving state (paper 5.1, eq. 15).
pub fn transition(
    lipm: &Lipm,
    x0: f64,
    v0: f64,
    exit_dir: f64,
    pivot_distance: f64,
    to: &ApexSpec,
    step: usize,
) -> Result<Transition, PlanError> {
    let k = lipm.time_constant();
    let l = pivot_distance;
    if exit_dir != to.entry_dir {
        return Err(PlanError::DirectionReversal { step });
    }
    if l.abs() < 1e-9 {
        return Err(PlanError::ZeroStepLength { step });
    }
    let e0 = lipm.orbital_energy(x0, v0);
    let e1 = to.energy(lipm);
    let x_acc = (2.0 * k * k * (e1 - e0) + l * l) / (2.0 * l);
    let r = x_acc / l;
    let lower = x0 / l;
    let upper = (l + to.position) / l;
    let ordered = exit_dir * l > 0.0;
    if !(ordered && r >= lower - TOL && r <= upper + TOL) {
        return Err(PlanError::RatioOutOfRange {
            step,
            r,
            lower,
            upper,
        });
    }
    let u2 = v0 * v0 + (x_acc * x_acc - x0 * x0) / (k * k);
    if !(u2 >= 0.0) {
        return Err(PlanError::ApexUnreachable { step });
    }
    let u = exit_dir * u2.sqrt();
    let t1 = lipm
        .time_between(x0, v0, x_acc, u)
        .ok_or(PlanError::ApexUnreachable { step })?;
    let t2 = lipm
        .time_between(x_acc - l, u, to.position, to.velocity)
        .ok_or(PlanError::ApexUnreachable { step })?;
    let scale = k.max(1e-3);
    if t1 < -TOL * scale * 1e3 || t2 < -TOL * scale * 1e3 {
        return Err(PlanError::ApexUnreachable { step });
    }
    Ok(Transition {
        x_acc,
        x_dec: l - x_acc,
        r,
        exchange_velocity: u,
        time_to_exchange: t1.max(0.0),
        time_to_apex: t2.max(0.0),
    })
}

/// Single-support time of the symmetric limit cycle with step `length` (between support points)
/// and apex speed `|velocity|`: `T = 2 k asinh(L / (2 k |v|))` (apex at the middle, `r = 1/2`).
pub fn nominal_single_support(lipm: &Lipm, length: f64, velocity: f64) -> f64 {
    let k = lipm.time_constant();
    2.0 * k * (length.abs() / (2.0 * k * velocity.abs())).asinh()
}
