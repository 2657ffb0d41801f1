//! Bad input gives a typed error naming the step and the condition, never a panic; random
//! feasible commands keep the ZMP in the support polygon; the two-step lateral placement reaches
//! the limit cycle from any initial state.

#[path = "stage1_support.rs"]
mod support;

use gait_core::command::CommandError;
use gait_core::stage1::coronal::{self, LateralTarget};
use gait_core::stage1::{
    Lipm, PlanError, Planner, Side, Stage1Config, Stage1Plan, StepCommand, WalkCommand,
};
use proptest::prelude::*;

fn err(cfg: Stage1Config, cmd: &WalkCommand) -> PlanError {
    match Planner::new(cfg).and_then(|p| p.plan(cmd)) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

fn regular() -> WalkCommand {
    WalkCommand::uniform(6, 0.15, 0.19, 0.082)
}

#[test]
fn stage1_bad_config() {
    let bad = |f: fn(&mut Stage1Config)| {
        let mut c = Stage1Config::default();
        f(&mut c);
        Planner::new(c).expect_err("invalid")
    };
    assert!(matches!(
        bad(|c| c.com_height = 0.0),
        PlanError::Parameter {
            name: "com_height",
            ..
        }
    ));
    assert!(matches!(
        bad(|c| c.com_height = -0.8),
        PlanError::Parameter {
            name: "com_height",
            ..
        }
    ));
    assert!(matches!(
        bad(|c| c.dt = 0.0),
        PlanError::Parameter { name: "dt", .. }
    ));
    assert!(matches!(
        bad(|c| c.dt = f64::NAN),
        PlanError::NotFinite { name: "dt" }
    ));
    assert!(matches!(
        bad(|c| c.gravity = f64::INFINITY),
        PlanError::NotFinite { name: "gravity" }
    ));
    assert!(matches!(
        bad(|c| c.zmp_filter_window = 0.5),
        PlanError::Parameter {
            name: "zmp_filter_window",
            ..
        }
    ));
    assert!(matches!(
        bad(|c| c.foot_separation = 0.5),
        PlanError::Parameter {
            name: "foot_separation",
            ..
        }
    ));
}

#[test]
fn stage1_no_steps() {
    let cmd = WalkCommand::uniform(0, 0.15, 0.19, 0.082);
    assert_eq!(
        err(Stage1Config::default(), &cmd),
        PlanError::Command(CommandError::NoSteps)
    );
}

#[test]
fn stage1_non_finite_step_fields() {
    let mut cmd = regular();
    cmd.steps[2].apex_velocity = f64::NAN;
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::StepParameter {
            step: 2,
            name: "apex_velocity",
            ..
        }
    ));
    let mut cmd = regular();
    cmd.steps[4].lateral_target = Some(f64::INFINITY);
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::StepParameter {
            step: 4,
            name: "lateral_target",
            ..
        }
    ));
}

#[test]
fn stage1_steps_beyond_the_limits() {
    let mut cmd = regular();
    cmd.steps[1].length = 0.6;
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::StepParameter {
            step: 1,
            name: "length",
            ..
        }
    ));
    let mut cmd = regular();
    cmd.steps[3].width = 0.05;
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::StepParameter {
            step: 3,
            name: "width",
            ..
        }
    ));
    let mut cmd = regular();
    cmd.steps[2].apex_offset = 0.2;
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::StepParameter {
            step: 2,
            name: "apex_offset",
            ..
        }
    ));
}

#[test]
fn stage1_ratio_out_of_range() {
    // From 0.05 m/s to 1.0 m/s over a 5 cm step: the exchange would lie beyond the next apex.
    let mut cmd = regular();
    cmd.steps[2] = StepCommand::new(0.05, 0.19, 1.0);
    match err(Stage1Config::default(), &cmd) {
        PlanError::RatioOutOfRange { step, r, upper, .. } => {
            assert_eq!(step, 2);
            assert!(r > upper);
        }
        e => panic!("{e:?}"),
    }
}

#[test]
fn stage1_apex_unreachable_and_direction() {
    let mut cmd = regular();
    cmd.steps[3].apex_velocity = 0.0;
    assert_eq!(
        err(Stage1Config::default(), &cmd),
        PlanError::ZeroApex { step: 3 }
    );
    let mut cmd = regular();
    cmd.steps[3].apex_velocity = -0.082;
    cmd.steps[3].length = -0.15;
    assert_eq!(
        err(Stage1Config::default(), &cmd),
        PlanError::DirectionReversal { step: 3 }
    );
    // A turn-around step on the far side of the foot: the CoM would have to pass over the foot
    // and still stop before it. With a forward length, the offset contradicts the length (the
    // CoM arrives from the front); with a backward one, the direction reverses.
    let mut cmd = regular();
    cmd.steps[3].apex_velocity = 0.0;
    cmd.steps[3].apex_offset = 0.02;
    let e = err(Stage1Config::default(), &cmd);
    assert!(
        matches!(
            e,
            PlanError::Command(CommandError::Contradiction {
                step: 3,
                name: "length",
                other: "apex_offset",
                ..
            })
        ),
        "{e:?}"
    );
    cmd.steps[3].length = -0.15;
    let e = err(Stage1Config::default(), &cmd);
    assert!(
        matches!(
            e,
            PlanError::DirectionReversal { step: 4 } | PlanError::DirectionReversal { step: 3 }
        ),
        "{e:?}"
    );
    // The CoM falls back before the apex: the low-level transition from a state that cannot
    // reach the next support (orbital energy of the wrong sign).
    let lipm = Lipm::new(0.8, 9.81);
    let apex =
        gait_core::stage1::sagittal::ApexSpec::from_command(0, 0.1, 0.0, 0.11).expect("apex");
    let e = gait_core::stage1::sagittal::transition(&lipm, -0.1, 0.05, 1.0, 0.15, &apex, 7);
    assert_eq!(e, Err(PlanError::ApexUnreachable { step: 7 }));
}

#[test]
fn stage1_single_support_too_short() {
    let cfg = Stage1Config {
        double_support: 0.5,
        zmp_filter_window: 0.5,
        ..Stage1Config::default()
    };
    let cmd = WalkCommand::uniform(4, 0.15, 0.19, 0.6);
    assert!(matches!(
        err(cfg, &cmd),
        PlanError::SingleSupportTooShort { .. }
    ));
}

#[test]
fn stage1_lateral_crossing_is_reported() {
    let mut cmd = WalkCommand::uniform(8, 0.15, 0.19, 0.082);
    for s in cmd.steps.iter_mut().skip(3) {
        s.lateral_target = Some(0.3);
    }
    assert!(matches!(
        err(Stage1Config::default(), &cmd),
        PlanError::CoMCrossesFoot { .. }
    ));
}

/// Issue 18: a 1e-6 m sole panicked in stage 1 (`f64::clamp` with min > max); it is refused
/// when the planner is made, naming `sole_length`, the value and the minimum in numbers.
#[test]
fn stage1_tiny_sole_is_refused_with_its_minimum() {
    let cfg = Stage1Config {
        sole_length: 1e-6,
        ..Stage1Config::default()
    };
    let e = Planner::new(cfg).expect_err("a 1 µm sole");
    assert!(matches!(
        e,
        PlanError::ParameterRange {
            name: "sole_length",
            ..
        }
    ));
    // 1e-3 sqrt(0.8 / 9.81) / 0.4 = 0.000714 m.
    let text = e.to_string();
    assert!(
        text.starts_with("sole_length = 0.000001 is invalid: expected a number in [0.000713"),
        "{text}"
    );
    // Just above the minimum the plan is made.
    let cfg = Stage1Config {
        sole_length: 7.2e-4,
        ..Stage1Config::default()
    };
    let planner = Planner::new(cfg).expect("at the minimum");
    let _ = planner.plan(&regular());
}

/// Issue 18: a lateral target on the first two steps was ignored (1e6 m gave the same
/// pattern); it is refused, and a target out of reach later on is refused with its range.
#[test]
fn stage1_lateral_targets_that_cannot_be_honoured_are_refused() {
    for j in 0..2 {
        let mut cmd = regular();
        cmd.steps[j].lateral_target = Some(1e6);
        let e = err(Stage1Config::default(), &cmd);
        assert_eq!(
            e,
            PlanError::LateralTargetTooEarly {
                step: j,
                value: 1e6
            }
        );
        assert!(e.to_string().contains("leave lateral_target unset (or 0"));
    }
    let mut cmd = regular();
    cmd.steps[3].lateral_target = Some(1e300);
    let e = err(Stage1Config::default(), &cmd);
    assert!(
        matches!(
            e,
            PlanError::StepParameter {
                step: 3,
                name: "lateral_target",
                ..
            }
        ),
        "{e}"
    );
    // 0 on the first two steps is the walking line they follow: accepted, the same plan.
    let mut zero = regular();
    zero.steps[0].lateral_target = Some(0.0);
    zero.steps[1].lateral_target = Some(0.0);
    let planner = Planner::new(Stage1Config::default()).expect("config");
    let (a, b) = (
        planner.plan(&zero).expect("0"),
        planner.plan(&regular()).expect("None"),
    );
    assert_eq!(a.com, b.com);
    // 0.095 m + 4 steps of 0.35 m.
    assert!(e.to_string().contains("expected a number in [-1.49"), "{e}");
    // A target from step 2 on is honoured: each placement aims two steps ahead and is
    // re-planned at the next exchange, so a target held from step 2 on is reached exactly at
    // the exchange onto foot 2 (an isolated one only in part, see `lateral.rs`).
    let mut cmd = regular();
    for s in cmd.steps.iter_mut().skip(2) {
        s.lateral_target = Some(0.02);
    }
    let plan = Planner::new(Stage1Config::default())
        .and_then(|p| p.plan(&cmd))
        .expect("a target on step 2");
    // The lateral piece that starts at the exchange onto foot 2 starts from the CoM there.
    let exchange = plan.steps[2].exchange_time;
    let piece = plan
        .pivots_y
        .iter()
        .find(|p| p.start == exchange)
        .expect("a lateral piece from the exchange");
    assert!(plan.clamps.is_empty(), "{:?}", plan.clamps);
    assert!((piece.position - 0.02).abs() < 1e-9, "{}", piece.position);
}

/// Issue 18: `step_length = 0` gave `acceleration ratio r = 1.0888 outside its admissible
/// range [1, 1]`; the message now says which keyword of which step to change, and to what.
#[test]
fn stage1_ratio_message_names_the_keywords_and_their_ranges() {
    let e = err(
        Stage1Config::default(),
        &WalkCommand::uniform(4, 0.0, 0.19, 0.082),
    );
    let text = e.to_string();
    assert!(
        text.contains("step 0 needs a length in about [0.00")
            && text.contains("(it is 0 m); no apex_velocity reaches it with this length"),
        "{text}"
    );
    // From 0.082 to 1 m/s over 5 cm: L >= k sqrt(v1^2 - v0^2) = 0.2846 m, and with 5 cm
    // |v1| <= sqrt(v0^2 + L^2 / k^2) = 0.1933 m/s.
    let mut cmd = regular();
    cmd.steps[2] = StepCommand::new(0.05, 0.19, 1.0);
    let text = err(Stage1Config::default(), &cmd).to_string();
    assert!(
        text.contains("step 2 needs a length in about [0.2846, 0.4000] m (it is 0.05 m) or |apex_velocity| in about [0.0000, 0.1933] m/s (it is 1 m/s)"),
        "{text}"
    );
}

/// A near-zero apex velocity made a single support of hours (and a numerical failure in the
/// lateral placement): it is refused with the slowest admissible speed.
#[test]
fn stage1_endless_single_support_is_refused() {
    let mut cmd = regular();
    cmd.steps[3].apex_velocity = 1e-9;
    match err(Stage1Config::default(), &cmd) {
        PlanError::SingleSupportTooLong {
            step,
            max,
            min_speed,
            ..
        } => {
            assert_eq!((step, max), (3, 10.0));
            assert!(min_speed > 1e-9 && min_speed < 1e-6, "{min_speed}");
        }
        e => panic!("{e}"),
    }
}

fn hostile_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..2.0f64,
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e-300),
        Just(-1e300),
        Just(f64::MIN_POSITIVE),
    ]
}

fn hostile_step() -> impl Strategy<Value = StepCommand> {
    (
        hostile_f64(),
        hostile_f64(),
        hostile_f64(),
        hostile_f64(),
        proptest::option::of(hostile_f64()),
    )
        .prop_map(
            |(length, apex_velocity, apex_offset, width, lateral_target)| {
                StepCommand::new(length, width, apex_velocity)
                    .with_apex_offset(apex_offset)
                    .with_lateral_target(lateral_target)
            },
        )
}

fn feasible_step() -> impl Strategy<Value = StepCommand> {
    (
        0.08..0.25f64,
        0.05..0.2f64,
        -0.03..0.03f64,
        0.16..0.24f64,
        -0.03..0.03f64,
    )
        .prop_map(|(length, apex_velocity, apex_offset, width, y)| {
            StepCommand::new(length, width, apex_velocity)
                .with_apex_offset(apex_offset)
                .with_lateral_target(y)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Hostile configurations and commands: an error or a plan, never a panic.
    #[test]
    fn stage1_hostile_input_never_panics(
        steps in proptest::collection::vec(hostile_step(), 0..6),
        com_height in hostile_f64(),
        dt in prop_oneof![Just(0.01), hostile_f64()],
        ds in prop_oneof![Just(0.1), hostile_f64()],
        left in any::<bool>(),
    ) {
        // Keep valid but extreme heights and steps from asking for absurd sample counts.
        let cfg = Stage1Config {
            com_height: if com_height.is_finite() && com_height > 0.0 { com_height.min(5.0) } else { com_height },
            dt: if dt > 0.0 && dt < 1e-4 { 1e-4 } else { dt },
            double_support: ds,
            ..Stage1Config::default()
        };
        let cmd = WalkCommand { first_swing: if left { Side::Left } else { Side::Right }, steps };
        let mut plan = Stage1Plan::default();
        if let Ok(p) = Planner::new(cfg) {
            let _ = p.plan_into(&cmd, &mut plan);
        }
    }

    /// Random feasible walks: the ZMP reference stays in the support polygon.
    #[test]
    fn stage1_zmp_in_support_polygon_for_random_walks(
        steps in proptest::collection::vec(feasible_step(), 1..10),
        left in any::<bool>(),
        backward in any::<bool>(),
    ) {
        let cfg = Stage1Config::default();
        let mut steps = steps;
        // The first two steps cannot have a lateral target.
        for s in steps.iter_mut().take(2) {
            s.lateral_target = None;
        }
        if backward {
            for s in &mut steps { s.apex_velocity = -s.apex_velocity; s.length = -s.length; }
        }
        let cmd = WalkCommand { first_swing: if left { Side::Left } else { Side::Right }, steps };
        let planner = Planner::new(cfg).expect("config");
        match planner.plan(&cmd) {
            Ok(plan) => {
                let (m, i) = support::zmp_margin(&cfg, &plan);
                prop_assert!(m > -1e-9, "ZMP outside by {} at sample {}", m, i);
            }
            // Large accelerations over short steps are legitimately infeasible, and so are
            // swings too short for the swing foot's limits. About 0.1 % of these walks end in
            // a lateral state the two-phase stop cannot bring to rest (a known limitation of
            // the stop, see the report); they are errors, not bad plans.
            Err(
                PlanError::RatioOutOfRange { .. }
                | PlanError::CoMCrossesFoot { .. }
                | PlanError::StartStop { .. }
                | PlanError::SwingTooShort { .. },
            ) => {}
            Err(e) => prop_assert!(false, "unexpected error {:?}", e),
        }
    }

    /// From any lateral state at the coming exchange, the two placements put the CoM on the limit
    /// cycle two steps later: at the world target, half a width from the next foot, with the
    /// limit-cycle velocity (simulated with the closed forms, to round-off).
    #[test]
    fn stage1_two_steps_reach_the_limit_cycle(
        w1 in -0.1..0.1f64, v1 in -0.5..0.5f64,
        t1 in 0.4..1.5f64, t2 in 0.4..1.5f64, t3 in 0.4..1.5f64,
        y in -0.2..0.2f64, half_width in 0.07..0.15f64, side in prop_oneof![Just(1.0), Just(-1.0)],
    ) {
        let lipm = Lipm::new(0.8, 9.81);
        let velocity = coronal::limit_cycle_velocity(&lipm, side, half_width, t3);
        let (y1, y2) = coronal::place_two_steps(&lipm, w1, v1, t1, t2, LateralTarget::World { y, velocity });
        let (w2, v2) = coronal::step_state(&lipm, y1, w1, v1, t1);
        let (w3, v3) = coronal::step_state(&lipm, y2, w2, v2, t2);
        prop_assert!((w3 - y).abs() < 1e-9 && (v3 - velocity).abs() < 1e-9);
        // Place the next foot half a width away: one more single support returns to the line.
        let y3 = y + side * half_width;
        let (w4, v4) = coronal::step_state(&lipm, y3, w3, v3, t3);
        // The round-off of the solve is amplified by up to cosh(t/k) ~ 200 per step here.
        prop_assert!((w4 - y).abs() < 1e-7 && (v4 + velocity).abs() < 1e-7);
    }
}
