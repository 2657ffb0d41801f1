//! `max_passes = 0`: the generator stops after pass 0, the unfiltered stage-1 pattern (waist on
//! the LIPM CoM), for comparison with the filtered one (physics validation, `docs/sim.md`).

use std::path::Path;

use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::regen::{Connection, RegenError};
use gait_core::robot::Robot;
use gait_core::stage1::WalkCommand;
use gait_core::Error;

fn gaitbot() -> Robot {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    Robot::load(root.join("models/gaitbot.toml")).expect("bundled model loads")
}

fn config(max_passes: usize) -> GeneratorConfig {
    let mut c = GeneratorConfig::default();
    c.filter.max_passes = max_passes;
    c.max_duration = 16.0;
    c
}

#[test]
fn stage1_only_is_pass_0_of_the_filter() {
    let robot = gaitbot();
    let command = WalkCommand::uniform(4, 0.15, 0.19, 0.082);
    let filtered = Generator::new(&robot, config(5))
        .expect("generator")
        .generate(&command.clone().into())
        .expect("filtered");
    let mut g0 = Generator::new(&robot, config(0)).expect("a generator without filter passes");
    let raw = g0.generate(&command.clone().into()).expect("stage 1 only");
    assert_eq!(raw.passes.len(), 1, "pass 0 only");
    assert!(filtered.passes.len() > 2);
    assert_eq!(raw.passes[0], filtered.passes[0]);
    assert_eq!(raw.zmp_multibody, filtered.zmp_of_pass(0));
    assert_eq!(raw.zmp_passes, raw.zmp_multibody);
    assert_eq!(raw.t(), filtered.t());
    assert_eq!(raw.converged, raw.passes[0].max_error <= 1e-3);
    // The waist is the LIPM CoM plus the nominal offset; the base of q is the waist.
    let offset = *g0.filter().waist_offset();
    for k in 0..raw.len() {
        let c = raw.stage1.com[k];
        let w = raw.waist[k];
        assert!((w.x - c.x - offset.x).abs() < 1e-12 && (w.y - c.y - offset.y).abs() < 1e-12);
        let q = raw.q_at(k);
        assert!(
            (q[0] - w.x).abs() < 1e-12 && (q[1] - w.y).abs() < 1e-12,
            "sample {k}"
        );
    }
    eprintln!(
        "4 steps: pass 0 max {:.2} mm rms {:.2} mm; final pass max {:.3} mm",
        1e3 * raw.passes[0].max_error,
        1e3 * raw.passes[0].rms_error,
        1e3 * filtered.passes.last().unwrap().max_error
    );

    // A stage-1-only pattern regenerates with a stage-1-only generator, not with a filter
    // (it holds no filter states to continue), and the other way round.
    let at = Connection::BeforeTouchdown {
        step: 2,
        seconds: 0.14,
    };
    let walk_on = WalkCommand::uniform(3, 0.15, 0.19, 0.082);
    let again = g0
        .regenerate(&raw, at, &walk_on.clone().into())
        .expect("stage-1-only regeneration");
    assert_eq!(again.passes.len(), 1);
    let mut g5 = Generator::new(&robot, config(5)).expect("generator");
    for (g, old) in [(&mut g5, &raw), (&mut g0, &filtered)] {
        match g.regenerate(old, at, &walk_on.clone().into()) {
            Err(Error::Regen(
                RegenError::Incompatible { .. } | RegenError::OtherGenerator { .. },
            )) => {}
            other => panic!("expected Incompatible, got {:?}", other.map(|p| p.len())),
        }
    }
}
