//! The streamed regeneration (`Generator::regenerate_start` / `regenerate_until`) against the
//! whole one (`regenerate_into`) on the paper's scenarios: the same pattern, sample by sample
//! as it becomes final and whole at the end, and its refusals.
//!
//! The two differ only in how the correction passes sum their preview window (per sample,
//! against the backward recursion over the pass), which is equal to round-off; the
//! tolerances below (1e-9 rad, 1e-9 m) leave six orders of magnitude for that round-off to
//! grow through the passes and stay far below anything physical.

mod regen_support;

use gait_core::command::{Command, VelocityCommand};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::regen::{Connection, RegenError};
use gait_core::stage1::Phase;
use gait_core::stage1::WalkCommand;
use gait_core::Error;
use regen_support::*;

/// The real-time setting: two passes, no pass 0, pass 1 evaluated every 30 ms.
fn real_time() -> GeneratorConfig {
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = 2;
    config.filter.evaluate_unfiltered = false;
    config.filter.intermediate_spacing = 0.03;
    config
}

/// The scenario's base pattern, its connection and the regeneration's command.
fn scenario_parts(g: &Generator, name: &str) -> (Pattern, Connection, Command) {
    let sc = scenario(name);
    let old = g
        .generate(&sc.base_command().expect("command").into())
        .expect("base");
    let r = &sc.regenerate[0];
    let cp = g.connection_point(&old, r.connection).expect("connection");
    let command = r.walk.command(cp.swing, &r.label).expect("command");
    (old, r.connection, command.into())
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn worst2(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| {
        m.max((x[0] - y[0]).abs()).max((x[1] - y[1]).abs())
    })
}

/// Streams `name` in chunks of `chunk` samples after a first call for `first`, checking at
/// every call that the samples declared final are the whole regeneration's, then the whole
/// pattern. Returns the samples final after the first call.
fn check_streamed(config: GeneratorConfig, name: &str, first: usize, chunk: usize) -> usize {
    let g = generator(config);
    let mut ws = g.new_workspace();
    let (old, at, command) = scenario_parts(&g, name);
    let whole = g
        .regenerate(&old, at, &command)
        .expect("whole regeneration");
    let k0 = whole.connection.expect("regenerated").sample;
    let (nq, n) = (whole.nq, whole.len());
    let mut streamed = g.new_pattern();
    let mut ready = g
        .regenerate_start(&mut ws, &old, at, &command, &mut streamed, k0 + first)
        .expect("streamed start");
    let after_first = ready;
    assert!(
        ready >= k0 + first && ready == streamed.ready,
        "{ready} < {k0} + {first}"
    );
    assert_eq!(streamed.len(), n);
    // The walk so far is copied at the next call (or the end): until then only the samples
    // from the connection on are final, the stage-1 references included.
    assert_eq!(streamed.history_pending, ready < n);
    assert_eq!(streamed.t()[k0..], whole.t()[k0..]);
    assert_eq!(streamed.zmp_reference()[k0..], whole.zmp_reference()[k0..]);
    assert_eq!(streamed.connection, whole.connection);
    loop {
        let from = if streamed.history_pending { k0 } else { 0 };
        if from == 0 {
            assert_eq!(streamed.t(), whole.t());
            assert_eq!(streamed.zmp_reference(), whole.zmp_reference());
            assert_eq!(streamed.stage1.phase, whole.stage1.phase);
        }
        let dq = worst(
            &streamed.q[from * nq..ready * nq],
            &whole.q[from * nq..ready * nq],
        );
        assert!(
            dq < 1e-9,
            "{name}: q of the final samples {from}..{ready} differ by {dq}"
        );
        // The torques of the final samples are there too (1e-9 in q and a moves them by
        // far less than 1e-6 N m).
        let nj = whole.dynamics.nj;
        let dtau = worst(
            &streamed.dynamics.tau[from * nj..ready * nj],
            &whole.dynamics.tau[from * nj..ready * nj],
        );
        assert!(dtau < 1e-6, "{name}: tau {from}..{ready} differ by {dtau}");
        // Every other array is whole before `ready` too (a regeneration may start there).
        let dz = worst2(
            &streamed.zmp_multibody[from..ready],
            &whole.zmp_multibody[from..ready],
        );
        let dw = streamed.waist[from..ready]
            .iter()
            .zip(&whole.waist[from..ready])
            .fold(0.0f64, |m, (a, b)| m.max((a - b).norm()));
        let d1 = streamed.filter_states.pass1_x[from..ready]
            .iter()
            .zip(&whole.filter_states.pass1_x[from..ready])
            .fold(0.0f64, |m, (a, b)| m.max((a.x - b.x).norm()));
        let mut dp = 0.0f64;
        for p in 0..whole.passes.len() {
            let r = p * n + from..p * n + ready;
            let (s, w) = (&streamed.zmp_passes[r.clone()], &whole.zmp_passes[r]);
            let d = s.iter().zip(w).fold(0.0f64, |m, (x, y)| {
                let same = |a: f64, b: f64| (a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-9;
                m.max(if same(x[0], y[0]) && same(x[1], y[1]) {
                    0.0
                } else {
                    1.0
                })
            });
            dp = dp.max(d);
        }
        assert!(
            dz < 1e-9 && dw < 1e-9 && d1 < 1e-9 && dp == 0.0,
            "{name}: {from}..{ready}: zmp {dz}, waist {dw}, pass-1 states {d1}, pass zmp {dp}"
        );
        if ready == n {
            break;
        }
        let next = g
            .regenerate_until(&mut ws, &old, &mut streamed, ready + chunk)
            .expect("streamed continuation");
        assert!(
            next >= (ready + chunk).min(n),
            "{next} after {ready} + {chunk}"
        );
        ready = next;
    }
    let (dv, da) = (worst(&streamed.v, &whole.v), worst(&streamed.a, &whole.a));
    let dz = worst2(&streamed.zmp_multibody, &whole.zmp_multibody);
    let dp = worst2(&streamed.zmp_passes, &whole.zmp_passes);
    println!(
        "{name}: first {} samples final after the first call, then in chunks of {chunk}; \
         |dv| {dv:e}, |da| {da:e}, |dzmp| {dz:e}, passes {}",
        after_first - k0,
        streamed.passes.len() - 1
    );
    assert!(dv < 1e-9 && da < 1e-8 && dz < 1e-9 && dp < 1e-9);
    assert_eq!(streamed.passes.len(), whole.passes.len());
    for (s, w) in streamed.passes.iter().zip(&whole.passes) {
        let same = |a: f64, b: f64| (a.is_nan() && b.is_nan()) || (a - b).abs() < 1e-9;
        assert!(same(s.max_error, w.max_error) && same(s.rms_error, w.rms_error));
    }
    assert_eq!(streamed.converged, whole.converged);
    assert_eq!(
        streamed.filter_states.correction_gains,
        whole.filter_states.correction_gains
    );
    for (s, w) in [
        (&streamed.waist, &whole.waist),
        (&streamed.com, &whole.com),
        (&streamed.left_hand, &whole.left_hand),
    ] {
        let d = s
            .iter()
            .zip(w)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).norm()));
        assert!(d < 1e-9, "{name}: {d}");
    }
    let (sc, wc) = (
        &streamed.filter_states.corrections_x,
        &whole.filter_states.corrections_x,
    );
    let dc = sc
        .iter()
        .zip(wc)
        .fold(0.0f64, |m, (a, b)| m.max((a.x - b.x).norm()));
    assert!(dc < 1e-9 && sc.len() == wc.len());
    assert_eq!(streamed.ready, n);
    after_first
}

#[test]
fn a_streamed_sudden_stop_is_the_whole_regeneration_in_the_real_time_setting() {
    let first = check_streamed(real_time(), "sudden_stop", 10, 7);
    // Two passes: the first samples are final long before the last (855 regenerated).
    let g = generator(real_time());
    let mut ws = g.new_workspace();
    let (old, at, command) = scenario_parts(&g, "sudden_stop");
    let k0 = g.connection_point(&old, at).expect("connection").sample;
    assert!(
        first - k0 < 100,
        "{} samples final after the first call",
        first - k0
    );
    let mut p = g.new_pattern();
    g.regenerate_start(&mut ws, &old, at, &command, &mut p, 0)
        .expect("start");
    assert!(p.ready > k0 && p.ready < p.len());
}

/// Three passes with the spacing: passes 1 and 2 thinned, the wavefront two passes deep.
#[test]
fn a_streamed_sudden_stop_is_the_whole_regeneration_with_two_thinned_passes() {
    let mut config = real_time();
    config.filter.max_passes = 3;
    check_streamed(config, "sudden_stop", 10, 13);
}

#[test]
fn a_streamed_step_change_is_the_whole_regeneration_with_every_pass() {
    // The default: pass 0 evaluated, five passes (the wavefront reaches far ahead).
    check_streamed(GeneratorConfig::default(), "step_change", 1, 50);
    check_streamed(real_time(), "step_change", 30, 200);
}

#[test]
fn a_streamed_regeneration_refuses_what_is_not_its_own() {
    let g = generator(real_time());
    let mut ws = g.new_workspace();
    let (old, at, command) = scenario_parts(&g, "sudden_stop");
    let mut p = g.new_pattern();
    let incompatible =
        |r: Result<usize, Error>| matches!(r, Err(Error::Regen(RegenError::Incompatible { .. })));
    // None under way.
    assert!(incompatible(g.regenerate_until(&mut ws, &old, &mut p, 10)));
    g.regenerate_start(&mut ws, &old, at, &command, &mut p, 0)
        .expect("start");
    // Another old pattern, another new one.
    let other = g
        .generate(&WalkCommand::uniform(4, 0.15, 0.19, 0.082).into())
        .expect("walk");
    let mut q = g.new_pattern();
    assert!(incompatible(
        g.regenerate_until(&mut ws, &other, &mut p, 10)
    ));
    assert!(incompatible(g.regenerate_until(&mut ws, &old, &mut q, 10)));
    // Generating with the workspace abandons it (its buffers are reused).
    g.generate_into(
        &mut ws,
        &WalkCommand::uniform(4, 0.15, 0.19, 0.082).into(),
        &mut q,
    )
    .expect("walk");
    assert!(incompatible(g.regenerate_until(&mut ws, &old, &mut p, 10)));
    // A refused connection starts nothing.
    assert!(g
        .regenerate_start(&mut ws, &old, Connection::At(-1.0), &command, &mut p, 0)
        .is_err());
    assert!(incompatible(g.regenerate_until(&mut ws, &old, &mut p, 10)));
    // A workspace of another generator is refused.
    let other_generator = generator(GeneratorConfig::default());
    let mut other_ws = other_generator.new_workspace();
    assert!(incompatible(g.regenerate_until(
        &mut other_ws,
        &old,
        &mut p,
        10
    )));
}

/// A streamed pattern whose history is copied is whole before `ready`, so a regeneration from one of its final
/// samples (the online walker's use: a command while a stream is under way) is the
/// regeneration of the same pattern streamed to its end, to the last bit (it reads nothing
/// after the connection); a connection where it is not final yet is refused.
#[test]
fn a_streamed_pattern_regenerates_from_its_final_samples() {
    let g = generator(real_time());
    let (old, at, command) = scenario_parts(&g, "step_change");
    let (mut ws, mut ws_whole) = (g.new_workspace(), g.new_workspace());
    let (mut partial, mut finished) = (g.new_pattern(), g.new_pattern());
    g.regenerate_start(&mut ws_whole, &old, at, &command, &mut finished, usize::MAX)
        .expect("streamed to the end");
    assert_eq!(finished.ready, finished.len());
    // The next single support's swing, 0.3 s before its touchdown, and the stream final
    // just past it.
    let k1 = finished.connection.expect("joined").sample;
    let t1 = finished.t()[k1];
    let land = finished
        .footsteps()
        .iter()
        .find(|f| f.touchdown > t1 + 0.6)
        .expect("a later step")
        .touchdown;
    let k2 = ((land - 0.3) / finished.dt).round() as usize;
    assert_ne!(finished.phase()[k2], Phase::DoubleSupport);
    let ready = g
        .regenerate_start(&mut ws, &old, at, &command, &mut partial, k2 + 1)
        .expect("streamed start");
    assert!(ready > k2 && ready < partial.len(), "{k2} {ready}");
    let new = Command::Velocity(
        VelocityCommand::new(0.1, 0.2),
        gait_core::command::Side::Left,
    );
    let at2 = Connection::At(finished.t()[k2]);
    // Until the stream's next call has copied the walk before its connection, a
    // regeneration from it is refused, naming that connection.
    assert!(partial.history_pending);
    match g.regenerate(&partial, at2, &new) {
        Err(Error::Regen(RegenError::HistoryPending { time })) => {
            assert_eq!(time, finished.t()[k1])
        }
        other => panic!("a regeneration from a pattern without its history: {other:?}"),
    }
    let settled = g
        .regenerate_until(&mut ws, &old, &mut partial, ready)
        .expect("the history copied");
    assert_eq!(settled, ready);
    assert!(!partial.history_pending);
    let from_partial = g.regenerate(&partial, at2, &new).expect("from the stream");
    let from_finished = g
        .regenerate(&finished, at2, &new)
        .expect("from the finished");
    assert_eq!(from_partial.q, from_finished.q);
    assert_eq!(from_partial.v, from_finished.v);
    assert_eq!(from_partial.a, from_finished.a);
    assert_eq!(from_partial.waist, from_finished.waist);
    assert_eq!(
        from_partial.filter_states.pass1_x,
        from_finished.filter_states.pass1_x
    );
    let bits = |p: &Pattern| -> Vec<u64> {
        p.zmp_multibody
            .iter()
            .chain(&p.zmp_passes)
            .flatten()
            .map(|x| x.to_bits())
            .collect()
    };
    assert_eq!(bits(&from_partial), bits(&from_finished));
    assert_eq!(from_partial.dynamics.tau, from_finished.dynamics.tau);
    // Beyond the final samples: refused, naming where the stream is final.
    let beyond = Connection::At(partial.t()[ready + 5]);
    match g.regenerate(&partial, beyond, &new) {
        Err(Error::Regen(RegenError::NotFinal { final_until, .. })) => {
            assert!((final_until - ready as f64 * partial.dt).abs() < 1e-12)
        }
        other => panic!("a connection beyond the final samples: {other:?}"),
    }
}
