//! Hostile generator input (issue 18): every refusal is a typed error that names the user's
//! keyword, its value and the admissible range in numbers; a pattern of another robot is not
//! regenerated; a proptest over the parameters and connection points finds nothing but typed
//! errors and finite patterns.

use std::path::{Path, PathBuf};

use gait_core::command::Command;
use gait_core::filter::{FilterConfig, FilterError};
use gait_core::generator::{Generator, GeneratorConfig, LimitError};
use gait_core::preview::PreviewError;
use gait_core::regen::{Connection, RegenError};
use gait_core::robot::{Robot, RobotDescription};
use gait_core::stage1::WalkCommand;
use gait_core::Error;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gaitbot() -> Robot {
    Robot::load(repo().join("models/gaitbot.toml")).expect("bundled model loads")
}

fn regular() -> Command {
    WalkCommand::uniform(14, 0.15, 0.19, 0.082).into()
}

fn refusal(config: GeneratorConfig) -> Error {
    match Generator::new(&gaitbot(), config) {
        Ok(_) => panic!("accepted: {config:?}"),
        Err(e) => e,
    }
}

/// gaitbot with its head three times as heavy: the same joint names and sizes, another
/// robot.
fn heavy_head() -> Robot {
    let urdf = std::fs::read_to_string(repo().join("models/gaitbot.urdf")).expect("urdf");
    let head = urdf.find("<link name=\"head\">").expect("a head link");
    let mass = head
        + urdf[head..]
            .find("<mass value=\"4.0\"/>")
            .expect("head mass");
    let heavy = format!(
        "{}<mass value=\"12.0\"/>{}",
        &urdf[..mass],
        &urdf[mass + "<mass value=\"4.0\"/>".len()..]
    );
    let description =
        RobotDescription::from_file(repo().join("models/gaitbot.toml")).expect("description");
    // The heavier head raises the CoM of the nominal posture: the LIPM height follows it.
    let model = gait_core::multibody::Model::from_urdf_str(&heavy, None).expect("heavier urdf");
    Robot::with_nominal_com_height(model, description).expect("heavier gaitbot loads")
}

/// Issue 18: `regenerate` joined a pattern of gaitbot to a regeneration on a gaitbot with a
/// 3x heavier head (the names match), the prefix being the other robot's. The pattern now
/// carries its generator's identity and the regeneration refuses it with a typed error; the
/// same generator, and an equal one, still regenerate it.
#[test]
fn a_pattern_of_another_robot_is_not_regenerated() {
    let light = Generator::new(&gaitbot(), GeneratorConfig::default()).expect("generator");
    let heavy = Generator::new(&heavy_head(), GeneratorConfig::default()).expect("generator");
    let old = light.generate(&regular()).expect("regular walk");
    let at = Connection::BeforeTouchdown {
        step: 6,
        seconds: 0.14,
    };
    let swing = light.connection_point(&old, at).expect("connection").swing;
    let walk_on: Command = WalkCommand {
        first_swing: swing,
        ..WalkCommand::uniform(6, 0.15, 0.19, 0.082)
    }
    .into();
    let err = heavy
        .regenerate(&old, at, &walk_on)
        .expect_err("another robot's pattern");
    assert!(
        matches!(err, Error::Regen(RegenError::OtherGenerator { .. })),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("another generator made it"),
        "{err}"
    );
    assert_ne!(light.identity(), heavy.identity());
    light
        .regenerate(&old, at, &walk_on)
        .expect("its own pattern");
    let twin = Generator::new(&gaitbot(), GeneratorConfig::default()).expect("generator");
    assert_eq!(twin.identity(), light.identity());
    twin.regenerate(&old, at, &walk_on)
        .expect("an equal generator's pattern");
}

/// Issue 18: `dt = 0.5` was accepted and reported converged. The LIPM's time constant
/// `sqrt(z / g)` (0.283 s on gaitbot, z = 0.784 m) must span at least 10 samples, so dt is at
/// most 0.0283 s; the message names dt, the value, the range in numbers, the reason and the
/// robot's com_height that sets it.
#[test]
fn a_coarse_sampling_period_is_refused_with_its_range() {
    for dt in [0.5, 0.03, 1e-5, 0.0, -0.01, f64::NAN, f64::INFINITY] {
        let err = refusal(GeneratorConfig {
            dt,
            ..GeneratorConfig::default()
        });
        let Error::Limit(LimitError::SamplingPeriod {
            min,
            max,
            com_height,
            ..
        }) = err
        else {
            panic!("dt = {dt}: {err:?}");
        };
        assert_eq!(com_height, 0.784352514455133);
        let tc = (0.784352514455133f64 / 9.81).sqrt();
        assert!(
            (max - tc / 10.0).abs() < 1e-12 && min == 1e-4,
            "{max} {min}"
        );
        let msg = err.to_string();
        assert!(msg.starts_with(&format!("dt = {dt} s")), "{msg}");
        assert!(
            msg.contains("0.0001 to 0.0282")
                && msg.contains("sqrt(z/g)")
                && msg.contains("com_height z = 0.784"),
            "{msg}"
        );
    }
    // The default and a fine sampling stay admissible.
    for dt in [0.01, 0.005, 0.001, 0.025] {
        Generator::new(
            &gaitbot(),
            GeneratorConfig {
                dt,
                ..GeneratorConfig::default()
            },
        )
        .unwrap_or_else(|e| panic!("dt = {dt}: {e}"));
    }
}

/// Issue 18: `max_steps = 0` was accepted at construction (every command then failed with
/// `command steps (GeneratorConfig::max_steps) has length 14, expected 0`).
#[test]
fn max_steps_out_of_range_is_refused_at_construction() {
    for max_steps in [0, GeneratorConfig::MAX_STEPS + 1] {
        let err = refusal(GeneratorConfig {
            max_steps,
            ..GeneratorConfig::default()
        });
        let msg = err.to_string();
        assert!(
            matches!(
                err,
                Error::Limit(LimitError::Range {
                    name: "max_steps",
                    ..
                })
            ),
            "{err:?}"
        );
        assert!(
            msg.contains(&format!("max_steps = {max_steps}")) && msg.contains("1 to 10000"),
            "{msg}"
        );
    }
}

/// Issue 18: the refusals of a too long walk and too many steps named internal fields
/// (`pattern samples (GeneratorConfig::max_duration / dt) has length 7612, expected 4001`,
/// `command steps (GeneratorConfig::max_steps) has length 14, expected 0`). They now name
/// the keyword, the numbers and what to change.
#[test]
fn too_long_a_walk_names_max_duration_and_max_steps() {
    let g = Generator::new(
        &gaitbot(),
        GeneratorConfig {
            max_steps: 10,
            ..GeneratorConfig::default()
        },
    )
    .expect("generator");
    let err = g.generate(&regular()).expect_err("14 steps in 10");
    let msg = err.to_string();
    assert!(matches!(
        err,
        Error::Limit(LimitError::Steps {
            steps: 14,
            max_steps: 10
        })
    ));
    assert!(
        msg.contains("max_steps = 10") && msg.contains("raise max_steps"),
        "{msg}"
    );
    assert!(!msg.contains("GeneratorConfig::"), "{msg}");

    let g = Generator::new(&gaitbot(), GeneratorConfig::default()).expect("generator");
    let long: Command = WalkCommand::uniform(60, 0.15, 0.19, 0.082).into();
    let err = g.generate(&long).expect_err("60 steps in 40 s");
    let msg = err.to_string();
    assert!(
        matches!(
            err,
            Error::Limit(LimitError::Duration { capacity: 4001, .. })
        ),
        "{err:?}"
    );
    assert!(
        msg.contains("max_duration = 40 s (4001 samples)")
            && msg.contains("raise max_duration to at least"),
        "{msg}"
    );
    assert!(!msg.contains("GeneratorConfig::"), "{msg}");
    // A max_duration beyond the one sample limit is refused at construction, in numbers.
    let err = refusal(GeneratorConfig {
        max_duration: 1e9,
        ..GeneratorConfig::default()
    });
    let msg = err.to_string();
    assert!(
        msg.starts_with("max_duration = 1000000000 s")
            && msg.contains("0.01 to 999.99 s")
            && msg.contains("100000 samples"),
        "{msg}"
    );
}

/// Issue 18: the max_passes limit was stated as 50 (core) for 100 and as 100 (binding) for
/// 101. One limit, `FilterConfig::MAX_PASSES`, in the core, and its message.
#[test]
fn max_passes_has_one_limit() {
    assert_eq!(FilterConfig::MAX_PASSES, 50);
    for max_passes in [51, 100, 101] {
        let err = refusal(GeneratorConfig {
            filter: FilterConfig {
                max_passes,
                ..FilterConfig::default()
            },
            ..GeneratorConfig::default()
        });
        let msg = err.to_string();
        assert!(
            msg.contains(&format!("max_passes = {max_passes}"))
                && msg.contains("and 50 filter passes"),
            "{msg}"
        );
    }
}

/// Issue 18: `qe = 0` gave `closed loop is not stable: spectral radius 1`, a NaN weight
/// `Riccati equation not solved: relative residual NaN`. The weights are checked first and the
/// message names them.
#[test]
fn preview_weights_are_checked_up_front() {
    type Case = (&'static str, fn(&mut FilterConfig, f64), &'static [f64]);
    let cases: [Case; 3] = [
        ("qe", |f, v| f.qe = v, &[0.0, -1.0, f64::NAN, f64::INFINITY]),
        ("r", |f, v| f.r = v, &[0.0, -1e-6, f64::NAN, f64::INFINITY]),
        ("qx", |f, v| f.qx = v, &[-1.0, f64::NAN, f64::INFINITY]),
    ];
    for (name, set, values) in cases {
        for &v in values {
            let mut filter = FilterConfig::default();
            set(&mut filter, v);
            let err = refusal(GeneratorConfig {
                filter,
                ..GeneratorConfig::default()
            });
            let msg = err.to_string();
            assert!(
                matches!(err, Error::Filter(FilterError::Parameter { name: n, .. }) if n == name),
                "{name} = {v}: {err:?}"
            );
            assert!(
                msg.starts_with(&format!("{name} = {v}")) && msg.contains("weight"),
                "{msg}"
            );
            assert!(
                !msg.contains("Riccati") && !msg.contains("spectral"),
                "{msg}"
            );
        }
    }
    // The same for a PreviewConfig given directly (it is public).
    let preview = gait_core::preview::PreviewConfig {
        qe: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        gait_core::preview::PreviewGains::new(&preview),
        Err(PreviewError::Parameter { name: "qe", .. })
    ));
}

mod hostile {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;
    use std::sync::{Mutex, OnceLock};

    /// A value of a parameter: mostly plausible (around `typical`), one time in about
    /// twenty hostile (NaN, infinities, zero, negative, huge, tiny), so that a case holds a
    /// hostile value in about half of the cases and a valid configuration in the rest.
    fn value(typical: f64) -> impl Strategy<Value = f64> {
        prop_oneof![
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(f64::NEG_INFINITY),
            1 => Just(0.0),
            1 => Just(-typical),
            1 => Just(1e300),
            1 => Just(1e-300),
            60 => (0.7f64..1.4).prop_map(move |s| s * typical),
            60 => Just(typical),
        ]
    }

    fn count(typical: usize) -> impl Strategy<Value = usize> {
        prop_oneof![
            1 => Just(0usize),
            1 => Just(51),
            1 => Just(usize::MAX),
            25 => Just(typical),
            5 => Just(2),
        ]
    }

    fn outcomes() -> &'static Mutex<BTreeMap<String, usize>> {
        static O: OnceLock<Mutex<BTreeMap<String, usize>>> = OnceLock::new();
        O.get_or_init(|| Mutex::new(BTreeMap::new()))
    }

    fn record(class: String) {
        *outcomes().lock().unwrap().entry(class).or_default() += 1;
    }

    /// The kind of an error, for the tally: its enum variant path, without values.
    fn kind(e: &Error) -> String {
        let debug = format!("{e:?}");
        debug
            .split([' ', '{', '('])
            .filter(|s| !s.is_empty())
            .take(2)
            .collect::<Vec<_>>()
            .join("::")
    }

    /// Every array of a pattern is finite (pass 0 may be NaN when not evaluated).
    fn assert_finite(p: &gait_core::generator::Pattern) {
        let finite3 =
            |v: &[gait_core::math::Vec3]| v.iter().all(|x| x.iter().all(|c| c.is_finite()));
        assert!(p.q.iter().chain(&p.v).chain(&p.a).all(|x| x.is_finite()));
        assert!(
            finite3(&p.com)
                && finite3(&p.waist)
                && finite3(p.left_foot())
                && finite3(p.right_foot())
        );
        assert!(p.zmp_multibody.iter().flatten().all(|x| x.is_finite()));
        assert!(p.passes.iter().skip(1).all(|s| s.max_error.is_finite()));
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 256,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Any configuration and connection: a typed error with a message, or a pattern whose
        /// arrays are all finite. No panic (a panic fails the case). Run by the test below,
        /// which then prints the tally.
        fn any_configuration_gives_a_typed_error_or_a_finite_pattern(
            dt in prop_oneof![4 => value(0.01), 1 => Just(0.005), 1 => Just(0.02)],
            swing_height in value(0.05),
            double_support in value(0.1),
            zmp_filter_window in value(0.1),
            rest_time in value(1.6),
            qe in value(1.0),
            qx in value(1e-3),
            r in value(1e-6),
            horizon in value(1.6),
            tolerance in value(1e-3),
            max_passes in count(5),
            spacing in prop_oneof![4 => Just(0.0), 2 => Just(0.03), 1 => value(0.03)],
            max_duration in value(40.0),
            max_steps in count(64),
            at in prop_oneof![1 => value(8.0), 3 => 0.0f64..12.0],
        ) {
            let filter = FilterConfig {
                qe, qx, r, horizon, tolerance, max_passes, intermediate_spacing: spacing,
                ..FilterConfig::default()
            };
            let config = GeneratorConfig {
                dt, swing_height, double_support, zmp_filter_window, rest_time, filter,
                max_duration, max_steps,
                ..GeneratorConfig::default()
            };
            let g = match Generator::new(&gaitbot(), config) {
                Ok(g) => g,
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    record(format!("construction: {}", kind(&e)));
                    return Ok(());
                }
            };
            let walk: Command = WalkCommand::uniform(6, 0.15, 0.19, 0.082).into();
            let old = match g.generate(&walk) {
                Ok(p) => p,
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    record(format!("generate: {}", kind(&e)));
                    return Ok(());
                }
            };
            assert_finite(&old);
            record("generate: finite pattern".into());
            let at = Connection::At(at);
            let swing = g.connection_point(&old, at).map(|c| c.swing).unwrap_or(gait_core::Side::Right);
            let walk_on: Command = WalkCommand { first_swing: swing, ..WalkCommand::uniform(3, 0.15, 0.19, 0.082) }.into();
            match g.regenerate(&old, at, &walk_on) {
                Ok(p) => {
                    assert_finite(&p);
                    record("regenerate: finite pattern".into());
                }
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    record(format!("regenerate: {}", kind(&e)));
                }
            }
        }
    }

    /// The property over 256 seeded cases (about 10 s), then the tally of its outcome classes
    /// (the numbers quoted in the closing note of issue 18).
    #[test]
    fn any_configuration_gives_a_typed_error_or_a_finite_pattern_tally() {
        any_configuration_gives_a_typed_error_or_a_finite_pattern();
        let o = outcomes().lock().unwrap();
        let total: usize = o
            .iter()
            .filter(|(k, _)| !k.starts_with("regenerate"))
            .map(|(_, v)| v)
            .sum();
        println!("{total} cases, outcome classes: {o:#?}");
        assert!(
            o.keys().any(|k| k.contains("finite pattern")),
            "no case generated a pattern: {o:?}"
        );
    }
}
