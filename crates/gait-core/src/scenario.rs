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
//! length = 0.15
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

use crate::generator::{Generator, Pattern};
use crate::regen::Connection;
use crate::stage1::{Side, StepCommand, WalkCommand};
use crate::Error;
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error as ThisError;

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
    /// A walk has no steps, or its uniform part is incomplete.
    #[error("invalid walk in {context}: {reason}")]
    Walk {
        /// Which walk (`"walk"` or the regeneration's label).
        context: String,
        /// What is wrong.
        reason: &'static str,
    },
}

/// One step of a walk in a scenario file (the fields of [`StepCommand`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Step length (m).
    pub length: f64,
    /// Apex velocity (m/s).
    pub apex_velocity: f64,
    /// Apex offset from the foot (m). Default 0.
    #[serde(default)]
    pub apex_offset: f64,
    /// Step width (m).
    pub width: f64,
    /// World `y` of the CoM at the exchange (m). Default: the walking line.
    #[serde(default)]
    pub lateral_target: Option<f64>,
}

/// A walk: the listed `step`s, then `steps` uniform steps (all of `steps`, `length`, `width`,
/// `apex_velocity`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkSpec {
    /// The foot that swings first. Default: the right foot for a base walk, the foot in the
    /// air for a regeneration.
    #[serde(default)]
    pub first_swing: Option<Side>,
    /// Number of uniform steps.
    #[serde(default)]
    pub steps: Option<usize>,
    /// Their length (m).
    #[serde(default)]
    pub length: Option<f64>,
    /// Their width (m).
    #[serde(default)]
    pub width: Option<f64>,
    /// Their apex velocity (m/s).
    #[serde(default)]
    pub apex_velocity: Option<f64>,
    /// Their apex offset (m). Default 0.
    #[serde(default)]
    pub apex_offset: Option<f64>,
    /// Their lateral target (m). Default: the walking line.
    #[serde(default)]
    pub lateral_target: Option<f64>,
    /// Steps before the uniform ones.
    #[serde(default)]
    pub step: Vec<StepSpec>,
}

impl WalkSpec {
    /// The walking command, with `first_swing` defaulting to `default_swing`. `context` names
    /// the walk in errors.
    pub fn command(&self, default_swing: Side, context: &str) -> Result<WalkCommand, Error> {
        let bad = |reason| ScenarioError::Walk {
            context: context.into(),
            reason,
        };
        let mut steps: Vec<StepCommand> = self
            .step
            .iter()
            .map(|s| StepCommand {
                length: s.length,
                apex_velocity: s.apex_velocity,
                apex_offset: s.apex_offset,
                width: s.width,
                lateral_target: s.lateral_target,
            })
            .collect();
        if let Some(n) = self.steps {
            let (Some(length), Some(width), Some(apex_velocity)) =
                (self.length, self.width, self.apex_velocity)
            else {
                return Err(bad("`steps` needs `length`, `width` and `apex_velocity`").into());
            };
            let step = StepCommand {
                length,
                apex_velocity,
                apex_offset: self.apex_offset.unwrap_or(0.0),
                width,
                lateral_target: self.lateral_target,
            };
            steps.extend(std::iter::repeat(step).take(n));
        }
        if steps.is_empty() {
            return Err(
                bad("no steps (give `steps = n` with its fields, or `[[step]]` entries)").into(),
            );
        }
        Ok(WalkCommand {
            first_swing: self.first_swing.unwrap_or(default_swing),
            steps,
        })
    }
}

/// A regeneration: where, and the walk from there on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

impl Scenario {
    /// Parses a scenario from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()).into())
    }

    /// Reads and parses a scenario file.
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

    /// The base walk's command.
    pub fn base_command(&self) -> Result<WalkCommand, Error> {
        self.walk.command(Side::Right, "walk")
    }

    /// Generates the base walk (label `"base"`) and every regeneration in order, each from the
    /// pattern before it. Returns the labelled patterns.
    pub fn run(&self, generator: &mut Generator) -> Result<Vec<(String, Pattern)>, Error> {
        let mut out = Vec::with_capacity(1 + self.regenerate.len());
        let base = generator.generate(&self.base_command()?)?;
        out.push(("base".to_string(), base));
        for r in &self.regenerate {
            let Some((_, previous)) = out.last() else {
                break;
            };
            let cp = generator.connection_point(previous, r.connection)?;
            let command = r.walk.command(cp.swing, &r.label)?;
            let pattern = generator.regenerate(previous, r.connection, &command)?;
            out.push((r.label.clone(), pattern));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            connection = { before_touchdown = { step = 6, seconds = 0.14 } }
            walk = { first_swing = "Left", step = [{ length = 0.2, apex_velocity = 0.1, width = 0.2 }] }
            "#,
        )
        .expect("parses");
        let c = s.base_command().expect("command");
        assert_eq!(c.steps.len(), 3);
        assert_eq!(c.first_swing, Side::Right);
        assert_eq!(c.steps[0].apex_offset, -0.02);
        assert_eq!(s.regenerate[0].connection, Connection::At(3.5));
        assert_eq!(
            s.regenerate[1].connection,
            Connection::BeforeTouchdown {
                step: 6,
                seconds: 0.14
            }
        );
        let r = s.regenerate[1]
            .walk
            .command(Side::Right, "b")
            .expect("command");
        assert_eq!(r.first_swing, Side::Left);
    }

    #[test]
    fn refuses_incomplete_walks_and_unknown_fields() {
        let incomplete = "name = \"t\"\n[walk]\nsteps = 2\nlength = 0.1\n";
        let s = Scenario::from_toml_str(incomplete).expect("parses");
        assert!(matches!(
            s.base_command(),
            Err(Error::Scenario(ScenarioError::Walk { .. }))
        ));
        let unknown = "name = \"t\"\n[walk]\nstep_count = 2\n";
        assert!(matches!(
            Scenario::from_toml_str(unknown),
            Err(Error::Scenario(ScenarioError::Parse(_)))
        ));
    }
}
