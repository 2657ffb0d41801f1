//! Infeasible regenerations are typed errors that say why, and they leave no panic.

mod regen_support;

use gait_core::generator::{GeneratorConfig, Pattern};
use gait_core::regen::{Connection, RegenError};
use gait_core::stage1::{PlanError, Side, WalkCommand};
use gait_core::Error;
use regen_support::*;

fn regen_err(
    g: &gait_core::generator::Generator,
    old: &Pattern,
    at: Connection,
    cmd: &WalkCommand,
) -> RegenError {
    match g.regenerate(old, at, &cmd.clone().into()) {
        Err(Error::Regen(e)) => {
            println!("{at:?}: {e}");
            e
        }
        other => panic!(
            "expected a regeneration error, got {:?}",
            other.map(|p| p.len())
        ),
    }
}

#[test]
fn regen_errors_say_why() {
    let g = generator(GeneratorConfig::default());
    let old = g
        .generate(&WalkCommand::uniform(14, 0.15, 0.19, 0.082).into())
        .expect("base");
    let duration = old.t()[old.len() - 1];
    let walk_on = |swing: Side, n: usize| WalkCommand {
        first_swing: swing,
        ..WalkCommand::uniform(n, 0.15, 0.19, 0.082)
    };
    let right = walk_on(Side::Right, 8);
    let before = |step, seconds| Connection::BeforeTouchdown { step, seconds };

    assert!(matches!(
        regen_err(&g, &old, Connection::At(-0.3), &right),
        RegenError::BeforeStart { .. }
    ));
    assert!(matches!(
        regen_err(&g, &old, Connection::At(duration + 1.0), &right),
        RegenError::AfterEnd { .. }
    ));
    assert!(matches!(
        regen_err(&g, &old, Connection::At(f64::NAN), &right),
        RegenError::NotFinite { .. }
    ));
    // Standing at the start, and the double support around a touchdown.
    assert!(matches!(
        regen_err(&g, &old, Connection::At(0.5), &right),
        RegenError::InDoubleSupport { .. }
    ));
    assert!(matches!(
        regen_err(&g, &old, before(6, -0.02), &right),
        RegenError::InDoubleSupport { .. }
    ));
    assert!(matches!(
        regen_err(&g, &old, before(16, 0.1), &right),
        RegenError::NoSuchStep {
            step: 16,
            steps: 16
        }
    ));
    assert!(matches!(
        regen_err(&g, &old, before(6, 0.14), &walk_on(Side::Left, 8)),
        RegenError::SwingSide {
            expected: Side::Right,
            got: Side::Left
        }
    ));
    // Too late to change anything: the foot lands 50 ms after the connection.
    assert!(matches!(
        regen_err(&g, &old, before(6, 0.05), &right),
        RegenError::SwingTooShort { .. }
    ));
    // A step shortened to 5 cm: the exchange would lie behind the CoM (eq. 15, r < x0 / L).
    let mut short = right.clone();
    short.steps[0].length = 0.05;
    assert!(matches!(
        regen_err(&g, &old, before(6, 0.14), &short),
        RegenError::Plan(PlanError::RatioOutOfRange { step: 0, .. })
    ));
    // One centimetre more under tight swing limits: too fast, then too abrupt.
    let mut wide = right.clone();
    wide.steps[0].length = 0.16;
    let g_fast = generator(GeneratorConfig {
        swing_limits: gait_core::stage1::SwingLimits {
            max_speed: 0.3,
            ..Default::default()
        },
        ..GeneratorConfig::default()
    });
    assert!(matches!(
        regen_err(&g_fast, &old, before(6, 0.14), &wide),
        RegenError::SwingTooFast { .. }
    ));
    let g_abrupt = generator(GeneratorConfig {
        swing_limits: gait_core::stage1::SwingLimits {
            max_acceleration: 2.0,
            ..Default::default()
        },
        ..GeneratorConfig::default()
    });
    assert!(matches!(
        regen_err(&g_abrupt, &old, before(6, 0.14), &wide),
        RegenError::SwingTooAbrupt { .. }
    ));
    // A step lengthened by 10 cm that late: the lateral CoM cannot be caught.
    let mut long = right.clone();
    long.steps[0].length = 0.25;
    assert!(matches!(
        regen_err(&g, &old, before(6, 0.14), &long),
        RegenError::Plan(PlanError::CoMCrossesFoot { .. })
    ));
    // A pattern of another generator (sampling period): its identity differs.
    let g5 = generator(GeneratorConfig {
        dt: 0.005,
        ..GeneratorConfig::default()
    });
    assert!(matches!(
        regen_err(&g5, &old, before(6, 0.14), &right),
        RegenError::OtherGenerator { .. }
    ));
}
