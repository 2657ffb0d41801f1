//! Scenario files: a base walk and the regenerations applied to it (TOML, documented in
//! `scenarios/README.md`).
//!
//! ```toml
//! name = "sudden_stop"
//! [walk]                         # the base walk: uniform steps ...
//! steps = 14
//! length = 0.15
//! width = 0.19
//! apex_velocity = 0.082
//!
//! [[regenerate]]                 # ... and regenerations, each from the pattern before it
//! label = "stop"
//! connection = { before_touchdown = { step = 6, seconds = 0.14 } }
//! [regenerate.walk]             # listed steps first, then uniform ones
//! steps = 3
//! length = -0.15
//! width = 0.19
//! apex_velocity = -0.082
//! [[regenerate.walk.step]]
//! length = 0.20
//! apex_velocity = 0.0
//! apex_offset = -0.02
//! width = 0.19
//! ```
//!
//! A regeneration's walk starts with the step in progress at the connection; its
//! `first_swing`, when not given, is the foot in the air there.

use crate::command::{check_step_count, CommandError, StepCommand, MAX_STEPS};
use crate::generator::{Generator, Pattern};
use crate::regen::Connection;
use crate::stage1::{Side, WalkCommand};
use crate::Error;
use serde::Deserialize;
use std::path::Path;
use thiserror::Error as ThisError;
use toml::{Table, Value};

/// A scenario file could not be read or is invalid.
#[derive(Debug, Clone, PartialEq, Eq, ThisError)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario {path}: {reason}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The TOML does not parse into a scenario.
    #[error("invalid scenario: {0}")]
    Parse(String),
    /// A walk has no steps.
    #[error("invalid walk in {context}: {reason}")]
    Walk {
        /// Which walk (its TOML key: `walk` or `regenerate[i].walk`).
        context: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A value is out of its admissible range.
    #[error("invalid scenario: {key} = {value} is invalid: expected {expected}")]
    Value {
        /// The TOML key, e.g. `regenerate[0].walk.step[2].length`.
        key: String,
        /// The value given.
        value: String,
        /// What is admissible, in numbers.
        expected: String,
    },
    /// A regeneration label is repeated or reserved.
    #[error("invalid scenario: the regeneration label '{label}' is {reason}; labels name the patterns and must be unique (the base walk is 'base')")]
    Label {
        /// The label.
        label: String,
        /// `"repeated"` or `"reserved"`.
        reason: &'static str,
    },
    /// A regeneration's `first_swing` is not the foot in the air at its connection.
    #[error("invalid scenario: {key} = {given:?}, but the {expected:?} foot is in the air at the connection (before the touchdown of step {step}; steps alternate from the base walk's first_swing)")]
    FirstSwing {
        /// The TOML key.
        key: String,
        /// The foot given.
        given: Side,
        /// The foot in the air.
        expected: Side,
        /// The connection's step.
        step: usize,
    },
}

/// Uniform steps of a walk: `steps` copies of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformSteps {
    /// How many (at most [`MAX_STEPS`]).
    pub steps: usize,
    /// The step, from the walk table's other keys.
    pub step: StepCommand,
}

/// A walk in a scenario file: `first_swing`, the listed `[[step]]` tables, then `steps`
/// uniform steps whose fields ([`StepCommand`]'s keys) sit in the walk table itself.
///
/// Read from a TOML table; the step fields are [`StepCommand`]'s, so a new step field needs no
/// change here. `steps` is bounded by [`MAX_STEPS`] before anything is allocated.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(try_from = "Table")]
pub struct WalkSpec {
    /// The foot that swings first. Default: the right foot for a base walk, the foot in the
    /// air for a regeneration.
    pub first_swing: Option<Side>,
    /// Steps before the uniform ones.
    pub step: Vec<StepCommand>,
    /// The uniform steps, if `steps` is given.
    pub uniform: Option<UniformSteps>,
}

/// `a`, `b` and `c` for a list of keys.
fn key_list(keys: &[&str]) -> String {
    let quoted: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}

fn parse_step(value: Value, key: &str) -> Result<StepCommand, String> {
    // Every field of a step is a number: for a type error, name the key of the value that is
    // not one (serde's message does not).
    let not_a_number = match &value {
        Value::Table(t) => t
            .iter()
            .find(|(_, v)| !(v.is_float() || v.is_integer()))
            .map(|(k, v)| format!("{key}: {k} = {v} is invalid: expected a number")),
        _ => None,
    };
    value.try_into().map_err(|e: toml::de::Error| {
        let e = e.message().trim().to_string();
        if e.starts_with("missing field") {
            format!("{key} needs {} ({e})", key_list(&StepCommand::REQUIRED))
        } else if e.starts_with("invalid type") {
            not_a_number.unwrap_or_else(|| format!("{key}: {e}"))
        } else {
            format!("{key}: {e}")
        }
    })
}

impl TryFrom<Table> for WalkSpec {
    type Error = String;

    fn try_from(mut table: Table) -> Result<Self, String> {
        let first_swing = match table.remove("first_swing") {
            Some(v) => Some(
                v.try_into()
                    .map_err(|e: toml::de::Error| format!("first_swing: {}", e.message().trim()))?,
            ),
            None => None,
        };
        let step = match table.remove("step") {
            Some(Value::Array(items)) => items
                .into_iter()
                .enumerate()
                .map(|(i, v)| parse_step(v, &format!("step[{i}]")))
                .collect::<Result<Vec<_>, _>>()?,
            Some(v) => return Err(format!("step must be an array of tables, got {v}")),
            None => Vec::new(),
        };
        let uniform = match table.remove("steps") {
            Some(v) => {
                let n = v
                    .as_integer()
                    .ok_or_else(|| format!("steps = {v} is invalid: expected an integer"))?;
                let steps = usize::try_from(n)
                    .ok()
                    .filter(|&n| n <= MAX_STEPS)
                    .ok_or_else(|| {
                        format!("steps = {n} is invalid: expected an integer in [0, {MAX_STEPS}] (gait_core::command::MAX_STEPS)")
                    })?;
                let step = parse_step(Value::Table(table), "`steps`")?;
                Some(UniformSteps { steps, step })
            }
            None => {
                if let Some(key) = table.keys().next().cloned() {
                    // An unknown key is reported as such; a step field needs `steps`.
                    parse_step(Value::Table(table), "the walk")
                        .err()
                        .filter(|e| e.contains("unknown field"))
                        .map_or(Ok(()), Err)?;
                    return Err(format!(
                        "`{key}` is a field of the uniform steps, which need `steps = n`"
                    ));
                }
                None
            }
        };
        Ok(Self {
            first_swing,
            step,
            uniform,
        })
    }
}

/// The TOML key of a step field in a walk.
fn step_key(context: &str, listed: usize, step: usize, name: &str) -> String {
    if step < listed {
        format!("{context}.step[{step}].{name}")
    } else {
        format!("{context}.{name}")
    }
}

impl WalkSpec {
    /// The walking command, with `first_swing` defaulting to `default_swing`, its values checked
    /// ([`WalkCommand::validate`]). `context` is the walk's TOML key (`walk`,
    /// `regenerate[0].walk`), named in errors.
    pub fn command(&self, default_swing: Side, context: &str) -> Result<WalkCommand, Error> {
        let listed = self.step.len();
        let total = listed + self.uniform.map_or(0, |u| u.steps);
        check_step_count(total).map_err(|e| match e {
            CommandError::TooManySteps { steps, max } => ScenarioError::Value {
                key: format!("{context}.steps"),
                value: steps.to_string(),
                expected: format!(
                    "at most {max} steps in all (gait_core::command::MAX_STEPS; {listed} listed)"
                ),
            },
            _ => ScenarioError::Walk {
                context: context.into(),
                reason: "no steps (give `steps = n` with its fields, or `[[step]]` entries)",
            },
        })?;
        let mut steps = Vec::with_capacity(total);
        steps.extend_from_slice(&self.step);
        if let Some(u) = self.uniform {
            steps.extend(std::iter::repeat_n(u.step, u.steps));
        }
        let command = WalkCommand {
            first_swing: self.first_swing.unwrap_or(default_swing),
            steps,
        };
        command.validate().map_err(|e| match e {
            CommandError::Step {
                step,
                name,
                value,
                range,
            } => ScenarioError::Value {
                key: step_key(context, listed, step, name),
                value: value.to_string(),
                expected: range.to_string(),
            },
            CommandError::Contradiction {
                step,
                name,
                value,
                other,
                other_value,
                rule,
            } => ScenarioError::Value {
                key: step_key(context, listed, step, name),
                value: value.to_string(),
                expected: format!(
                    "a value agreeing with {} = {other_value}: {rule}",
                    step_key(context, listed, step, other)
                ),
            },
            other => ScenarioError::Parse(other.to_string()),
        })?;
        Ok(command)
    }
}

/// A regeneration: where, and the walk from there on.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegenSpec {
    /// Its name in outputs.
    pub label: String,
    /// Where the new pattern joins the previous one.
    pub connection: Connection,
    /// The walk from the step in progress on.
    pub walk: WalkSpec,
}

/// A scenario: a base walk and regenerations, each applied to the pattern before it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Its name.
    pub name: String,
    /// What it shows.
    #[serde(default)]
    pub description: String,
    /// The base walk (from standing).
    pub walk: WalkSpec,
    /// The regenerations, in order.
    #[serde(default)]
    pub regenerate: Vec<RegenSpec>,
}

/// The foot in the air at a `before_touchdown` connection, `None` for an `at` connection: the
/// foot that lands at that step (steps alternate from the base walk's `first_swing`, also
/// across regenerations, whose first step swings the foot in the air). An `at` connection's
/// foot is known only on the pattern.
fn expected_swing(first: Side, at: Connection) -> Option<(Side, usize)> {
    match at {
        Connection::BeforeTouchdown { step, .. } if step % 2 == 1 => Some((first.other(), step)),
        Connection::BeforeTouchdown { step, .. } => Some((first, step)),
        Connection::At(_) => None,
    }
}

impl Scenario {
    /// Parses a scenario from TOML text and validates it ([`Scenario::validate`]).
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        let scenario: Self =
            toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = crate::io::read_text(path, crate::io::MAX_TOML_BYTES).map_err(|e| {
            ScenarioError::Io {
                path: e.path().to_owned(),
                reason: e.reason(),
            }
        })?;
        Self::from_toml_str(&text)
    }

    /// Checks what can be checked without a robot: every walk has valid steps, labels are
    /// unique and not `base`, and a regeneration's `first_swing`, when given with a
    /// `before_touchdown` connection, is the foot in the air there.
    pub fn validate(&self) -> Result<(), Error> {
        self.base_command()?;
        for (i, r) in self.regenerate.iter().enumerate() {
            let reason = if r.label == "base" {
                Some("reserved")
            } else if self.regenerate[..i].iter().any(|o| o.label == r.label) {
                Some("repeated")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(ScenarioError::Label {
                    label: r.label.clone(),
                    reason,
                }
                .into());
            }
            self.regeneration_command(i)?;
        }
        Ok(())
    }

    /// The base walk's command.
    pub fn base_command(&self) -> Result<WalkCommand, Error> {
        self.walk.command(Side::Right, "walk")
    }

    /// Regeneration `i`'s command, its `first_swing` resolved as far as the file allows: the
    /// foot in the air at a `before_touchdown` connection, else the given one or the base
    /// walk's first swing ([`Scenario::run`] takes the foot in the air on the pattern).
    pub fn regeneration_command(&self, i: usize) -> Result<WalkCommand, Error> {
        let r = &self.regenerate[i];
        let first = self.walk.first_swing.unwrap_or(Side::Right);
        let context = format!("regenerate[{i}].walk");
        match (expected_swing(first, r.connection), r.walk.first_swing) {
            (Some((expected, step)), Some(given)) if given != expected => {
                Err(ScenarioError::FirstSwing {
                    key: format!("{context}.first_swing"),
                    given,
                    expected,
                    step,
                }
                .into())
            }
            (Some((expected, _)), _) => r.walk.command(expected, &context),
            (None, _) => r.walk.command(first, &context),
        }
    }

    /// Generates the base walk (label `"base"`) and every regeneration in order, each from the
    /// pattern before it. Returns the labelled patterns.
    pub fn run(&self, generator: &Generator) -> Result<Vec<(String, Pattern)>, Error> {
        let mut out = Vec::with_capacity(1 + self.regenerate.len());
        let base = generator.generate(&self.base_command()?.into())?;
        out.push(("base".to_string(), base));
        for (i, r) in self.regenerate.iter().enumerate() {
            let Some((_, previous)) = out.last() else {
                break;
            };
            let cp = generator.connection_point(previous, r.connection)?;
            let command = r.walk.command(cp.swing, &format!("regenerate[{i}].walk"))?;
            let pattern = generator.regenerate(previous, r.connection, &command.into())?;
            out.push((r.label.clone(), pattern));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn invalid(text: &str) -> String {
        match Scenario::from_toml_str(text) {
            Err(Error::Scenario(e)) => e.to_string(),
            other => panic!("expected a scenario error, got {other:?}"),
        }
    }

    #[test]
    fn parses_uniform_and_listed_steps_and_connections() {
        let s = Scenario::from_toml_str(
            r#"
            name = "t"
            [walk]
            steps = 2
            length = 0.15
            width = 0.19
            apex_velocity = 0.082
            [[walk.step]]
            length = 0.1
            apex_velocity = 0.0
            apex_offset = -0.02
            width = 0.2
            [[regenerate]]
            label = "a"
            connection = { at = 3.5 }
            walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.05 }
            [[regenerate]]
            label = "b"
            connection = { before_touchdown = { step = 7, seconds = 0.14 } }
            walk = { first_swing = "Left", step = [{ length = 0.2, apex_velocity = 0.1, width = 0.2 }] }
            "#,
        )
        .expect("parses");
        let c = s.base_command().expect("command");
        assert_eq!(c.steps.len(), 3);
        assert_eq!(c.first_swing, Side::Right);
        assert_eq!(c.steps[0].apex_offset, -0.02);
        assert_eq!(c.steps[1], StepCommand::new(0.15, 0.19, 0.082));
        assert_eq!(s.regenerate[0].connection, Connection::At(3.5));
        assert_eq!(
            s.regenerate[1].connection,
            Connection::BeforeTouchdown {
                step: 7,
                seconds: 0.14
            }
        );
        let r = s.regeneration_command(1).expect("command");
        assert_eq!(r.first_swing, Side::Left);
    }

    #[test]
    fn refuses_incomplete_walks_and_unknown_fields() {
        let e = invalid("name = \"t\"\n[walk]\nsteps = 2\nlength = 0.1\n");
        assert!(
            e.contains("`steps` needs `length`, `width` and `apex_velocity`"),
            "{e}"
        );
        let e = invalid("name = \"t\"\n[walk]\nstep_count = 2\n");
        assert!(e.contains("unknown field `step_count`"), "{e}");
        let e = invalid("name = \"t\"\n[walk]\nlength = 0.1\n");
        assert!(
            e.contains("`length` is a field of the uniform steps"),
            "{e}"
        );
        let e = invalid("name = \"t\"\n[walk]\n");
        assert!(e.contains("no steps"), "{e}");
        let e = invalid(
            "name = \"t\"\n[walk]\nsteps = 2\nlength = 'abc'\nwidth = 0.19\napex_velocity = 0.1\n",
        );
        assert!(
            e.contains("length = \"abc\" is invalid: expected a number"),
            "{e}"
        );
    }

    /// Issue 18: `steps = 1000000000` aborted with a 48 GB allocation and
    /// `steps = 4611686018427387904` panicked with `capacity overflow`; both are refused at
    /// parse time, naming the key, the value and the range.
    #[test]
    fn refuses_step_counts_beyond_the_limit_before_allocating() {
        for n in ["1000000000", "4611686018427387904", "-1"] {
            let base = format!(
                "name = \"t\"\n[walk]\nsteps = {n}\nlength = 0.15\nwidth = 0.19\napex_velocity = 0.082\n"
            );
            let e = invalid(&base);
            assert!(
                e.contains(&format!(
                    "steps = {n} is invalid: expected an integer in [0, 10000]"
                )),
                "{e}"
            );
            let regen = format!(
                "name = \"t\"\n[walk]\nsteps = 4\nlength = 0.15\nwidth = 0.19\napex_velocity = 0.082\n\
                 [[regenerate]]\nlabel = \"a\"\nconnection = {{ at = 3.0 }}\n[regenerate.walk]\n\
                 steps = {n}\nlength = 0.15\nwidth = 0.19\napex_velocity = 0.082\n"
            );
            let e = invalid(&regen);
            assert!(e.contains(&format!("steps = {n} is invalid")), "{e}");
        }
        // Listed and uniform steps together.
        let listed = "[[walk.step]]\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\n";
        let e = invalid(&format!(
            "name = \"t\"\n[walk]\nsteps = 10000\nlength = 0.15\nwidth = 0.19\napex_velocity = 0.082\n{listed}"
        ));
        assert!(
            e.contains("walk.steps = 10001 is invalid: expected at most 10000 steps"),
            "{e}"
        );
    }

    #[test]
    fn step_values_are_checked_with_their_key() {
        let e = invalid(
            "name = \"t\"\n[walk]\nsteps = 2\nlength = -0.15\nwidth = 0.19\napex_velocity = 0.082\n",
        );
        assert!(
            e.starts_with(
                "invalid scenario: walk.length = -0.15 is invalid: expected a value agreeing \
                 with walk.apex_velocity = 0.082: a forward step"
            ),
            "{e}"
        );
        let e = invalid(
            "name = \"t\"\n[walk]\n[[walk.step]]\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\nturn = 2.0\n",
        );
        assert_eq!(
            e,
            "invalid scenario: walk.step[0].turn = 2 is invalid: expected a number in [-1.5707963267948966, 1.5707963267948966]"
        );
        let e = invalid(
            "name = \"t\"\n[walk]\n[[walk.step]]\nlength = 0.1\nwidth = 0.19\napex_velocity = nan\n",
        );
        assert_eq!(
            e,
            "invalid scenario: walk.step[0].apex_velocity = NaN is invalid: expected a finite number"
        );
    }

    /// The label and foot-parity checks that were the binding's only are the core's.
    #[test]
    fn refuses_repeated_labels_and_the_wrong_first_swing() {
        let walk = "walk = { steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }\n";
        let base =
            "name = 't'\n[walk]\nsteps = 9\nlength = 0.1\nwidth = 0.19\napex_velocity = 0.1\n";
        let e = invalid(&format!(
            "{base}[[regenerate]]\nlabel = 'a'\nconnection = {{ at = 5.0 }}\n{walk}\
             [[regenerate]]\nlabel = 'a'\nconnection = {{ at = 6.0 }}\n{walk}"
        ));
        assert!(e.contains("label 'a' is repeated"), "{e}");
        let e = invalid(&format!(
            "{base}[[regenerate]]\nlabel = 'base'\nconnection = {{ at = 5.0 }}\n{walk}"
        ));
        assert!(e.contains("label 'base' is reserved"), "{e}");
        let e = invalid(&format!(
            "{base}[[regenerate]]\nlabel = 'a'\nconnection = {{ before_touchdown = {{ step = 6, seconds = 0.1 }} }}\n\
             walk = {{ first_swing = 'Left', steps = 1, length = 0.1, width = 0.19, apex_velocity = 0.1 }}\n"
        ));
        assert!(
            e.contains("regenerate[0].walk.first_swing = Left, but the Right foot is in the air"),
            "{e}"
        );
    }
}
