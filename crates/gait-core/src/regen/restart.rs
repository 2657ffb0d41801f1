//! Stage 1 restarted from a single support in progress (paper 5.1): the state is checked, the
//! planner plans the new command from it ([`crate::stage1::Planner`] with a moving origin),
//! and the swing foot gets a [`SwingPolynomial`] from its state to the new landing.
//!
//! The planner's errors ([`PlanError`]) become [`RegenError::Plan`] here; the errors only a
//! restart can have (wrong swing foot, a connection in a double support, an infeasible swing)
//! are [`RegenError`]s of their own.

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{RegenError, SwingPolynomial};
use crate::stage1::references::{swing_yaw_from, swing_yaw_peak_acceleration};
use crate::stage1::{Origin, PlanError, Planner, Stage1Plan, Stage1State, WalkCommand};

/// Checks that `state` is finite and a single support of `command`'s first swing foot.
fn check_state(state: &Stage1State, command: &WalkCommand) -> Result<(), RegenError> {
    let values = [
        state.time,
        state.pivot[0],
        state.pivot[1],
        state.com[0],
        state.com[1],
        state.com_velocity[0],
        state.com_velocity[1],
        state.world_com[0][0],
        state.world_com[0][1],
        state.world_com[1][0],
        state.world_com[1][1],
        state.world_com[2][0],
        state.world_com[2][1],
        state.swing_yaw[0],
        state.swing_yaw[1],
        state.swing_yaw[2],
        state.support.yaw,
        state.support.path[0],
        state.support.path[1],
        state.swing_origin.yaw,
        state.support.touchdown,
        state.swing_origin.liftoff,
    ];
    let vectors = [
        state.support.position,
        state.swing_origin.position,
        state.swing_position,
        state.swing_velocity,
        state.swing_acceleration,
    ];
    if !(values.iter().all(|v| v.is_finite())
        && vectors.iter().all(|v| v.iter().all(|x| x.is_finite())))
    {
        return Err(PlanError::NotFinite { name: "state" }.into());
    }
    let swing = state.support.side.other();
    if state.swing_origin.side != swing {
        return Err(PlanError::Parameter {
            name: "state.swing_origin.side",
            value: f64::NAN,
            expected: "the foot other than state.support.side",
        }
        .into());
    }
    if command.first_swing != swing {
        return Err(RegenError::SwingSide {
            expected: swing,
            got: command.first_swing,
        });
    }
    if !(state.swing_origin.liftoff < state.time && state.support.touchdown < state.time) {
        return Err(RegenError::InDoubleSupport { time: state.time });
    }
    Ok(())
}

impl Planner {
    /// Plans `command` from a single support in progress (paper 5.1) into `plan`, reusing its
    /// buffers; on error `plan` holds partial results.
    ///
    /// The command's first step is the step in progress: it places the swinging foot
    /// (`command.first_swing` must be it), measured from the support foot. The support point
    /// stays where it is, so the CoM keeps its position, velocity and acceleration at
    /// `state.time`:
    /// * sagittal: the exchange onto the first step's foot follows from eq. (15) with the CoM
    ///   state relative to the support point; the ratio must put the exchange ahead of the
    ///   CoM, `r >= x0 / x_sl` ([`PlanError::RatioOutOfRange`]; the paper's `r > |x0 / x_sl|`
    ///   is this check for a CoM already past the support point). The CoM leaves the support
    ///   in the direction of its divergent component `x0 + k x0'`. The remaining single
    ///   support is the time to that exchange; later steps are planned apex to apex as in
    ///   [`Planner::plan_into`], then the capture and closing steps.
    /// * coronal: the lateral state at the coming exchange follows from eqs. (2)-(3) over the
    ///   remaining single support, and the placements from it as in a new walk (paper 5.1 B),
    ///   so the first foot's lateral position adapts by itself to the new timing.
    /// * the swing foot follows a [`SwingPolynomial`] from its state to the new landing,
    ///   refused when it would be too short, fast or abrupt ([`crate::stage1::SwingLimits`]);
    ///   its yaw turns from its state to the landing's yaw (C2).
    /// * a turned support foot: all of this in the path coordinates of the plan that placed it
    ///   (the state's pendulum is in them, [`Stage1State::support_map`]), the command's steps
    ///   measured along its heading, and the world CoM kept C2 when the old walk was turning
    ///   at the connection ([`crate::stage1::heading::ComBlend`]).
    ///
    /// A CoM that would come to rest over its support point is refused
    /// ([`PlanError::ApexUnreachable`]); one that leaves it in the direction opposite to the
    /// first step's apex too ([`PlanError::DirectionReversal`]): during the capture step the
    /// CoM is already falling back towards its rest point, so only a walk backward can
    /// continue from there.
    ///
    /// The plan covers the samples from the first sample time at or after `state.time`
    /// (`t[0]`, absolute times) to the end; `footsteps` starts with `state.swing_origin` and
    /// `state.support` (its lift-off replaced), and step indices (in `steps`, `clamps` and
    /// errors) count from the command's first step.
    pub fn plan_from_state_into(
        &self,
        state: &Stage1State,
        command: &WalkCommand,
        plan: &mut Stage1Plan,
    ) -> Result<(), RegenError> {
        plan.clear();
        self.check_command(command)?;
        check_state(state, command)?;
        let k = self.lipm().time_constant();
        let xi = state.com[0] - state.pivot[0] + k * state.com_velocity[0];
        if !(xi.abs() > 1e-9) {
            // The CoM comes to rest over the support point: it never leaves it.
            return Err(PlanError::ApexUnreachable { step: 0 }.into());
        }
        let origin = Origin::Moving {
            state,
            exit_dir: xi.signum(),
        };
        self.plan_steps(command, origin, plan)?;
        let blend = self.com_blend(state, plan);
        let landing = plan.footsteps[2];
        let polynomial = SwingPolynomial::new(
            &self.config().swing_limits,
            state.time,
            &state.swing_position,
            &state.swing_velocity,
            &state.swing_acceleration,
            landing.touchdown,
            &landing.position,
        )?;
        let limit = self.config().swing_limits.max_yaw_acceleration;
        let yaw_acceleration = swing_yaw_peak_acceleration(
            state.swing_yaw,
            landing.yaw,
            state.time,
            landing.touchdown,
        );
        if !(yaw_acceleration <= limit) {
            return Err(RegenError::SwingYawTooAbrupt {
                acceleration: yaw_acceleration,
                limit,
            });
        }
        // The swings after the regenerated one, held to the same limits.
        self.check_swings(origin, plan)?;
        let k0 = (state.time / self.config().dt - 1e-9).ceil().max(0.0) as usize;
        let first_swing = |t: f64| {
            let yaw = swing_yaw_from(
                state.swing_yaw,
                landing.yaw,
                state.time,
                landing.touchdown,
                t,
            );
            (polynomial.at(t), yaw)
        };
        Ok(self.sample(plan, k0, Some(&first_swing), blend.as_ref())?)
    }
}
