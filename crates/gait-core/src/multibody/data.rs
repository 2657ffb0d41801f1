//! [`Data`]: every buffer the multibody algorithms write, sized once from a [`Model`].

use super::centroidal::{Centroidal, Com, Momentum, Zmp};
use super::contact::{ContactWrenches, Wrench};
use super::kinematics::{FastJoint, Motion};
use super::{Model, Pose3};
use crate::math::Vec3;

/// Workspace and results of the multibody algorithms for one [`Model`].
///
/// Made by [`Data::new`] (or [`Model::create_data`]); its buffers are never resized, so the
/// algorithms allocate nothing. One `Data` per thread; a `Data` must only be used with the
/// model it was made from (checked in debug builds).
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    /// Forward kinematics: world placement of every body (`world_from_body`), body 0 the world.
    pub(crate) world_from_body: Vec<Pose3>,
    /// Forward kinematics with motion: spatial velocity of every body, in the body frame.
    pub(crate) velocity: Vec<Motion>,
    /// Forward kinematics with motion: spatial acceleration of every body, in the body frame.
    pub(crate) acceleration: Vec<Motion>,
    /// Frame placements: world placement of every frame (`world_from_frame`).
    pub(crate) world_from_frame: Vec<Pose3>,
    /// Centre of mass, written by the centroidal algorithms.
    pub(crate) com: Com,
    /// Centroidal momentum and its rate, written by the centroidal algorithms.
    pub(crate) centroidal: Centroidal,
    /// The last multibody ZMP.
    pub(crate) zmp: Zmp,
    /// Total mass of the model (kg), cached.
    pub(crate) mass: f64,
    /// The model's `parent_from_joint` in rotation-matrix form, cached for the recursions.
    pub(crate) parent_from_joint: Vec<Pose3>,
    /// The frames' `body_from_frame` in rotation-matrix form, cached for frame placements.
    pub(crate) body_from_frame: Vec<Pose3>,
    /// Each body's joint classified for the forward pass's fast path.
    pub(crate) fast_joints: Vec<FastJoint>,
    /// Inverse dynamics: each body's momentum rate (world axes, about the world origin), then
    /// in the backward pass the wrench its joint transmits.
    pub(crate) body_rate: Vec<Wrench>,
    /// Inverse dynamics: the joint torques.
    pub(crate) tau: Vec<f64>,
    /// Inverse dynamics: the total contact wrench and its split between the soles.
    pub(crate) contact: ContactWrenches,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let nb = model.nbodies();
        let zero = Motion::zero();
        let zero_momentum = Momentum {
            linear: Vec3::zeros(),
            angular: Vec3::zeros(),
        };
        let parent_from_joint: Vec<Pose3> = model
            .parent_from_joint
            .iter()
            .map(|x| nalgebra::convert(*x))
            .collect();
        let fast_joints = model
            .joint_kinds
            .iter()
            .zip(&parent_from_joint)
            .enumerate()
            .map(|(i, (kind, placement))| {
                if i < 2 {
                    FastJoint::General
                } else {
                    FastJoint::of(kind, placement)
                }
            })
            .collect();
        Data {
            world_from_body: vec![Pose3::identity(); nb],
            velocity: vec![zero; nb],
            acceleration: vec![zero; nb],
            world_from_frame: vec![Pose3::identity(); model.frames.len()],
            com: Com::default(),
            centroidal: Centroidal {
                com: Com::default(),
                momentum: zero_momentum,
                rate: zero_momentum,
            },
            zmp: Zmp::default(),
            mass: model.mass(),
            parent_from_joint,
            fast_joints,
            body_rate: vec![Wrench::default(); nb],
            tau: vec![0.0; model.njoints()],
            contact: ContactWrenches::default(),
            body_from_frame: model
                .frames
                .iter()
                .map(|f| nalgebra::convert(f.body_from_frame))
                .collect(),
        }
    }

    /// World placement of body `i` from the last forward kinematics (`None` out of range).
    pub fn world_from_body(&self, i: usize) -> Option<&Pose3> {
        self.world_from_body.get(i)
    }

    /// World placements of all bodies from the last forward kinematics.
    pub fn world_from_bodies(&self) -> &[Pose3] {
        &self.world_from_body
    }

    /// Spatial velocity of body `i` (body frame) from the last [`super::forward_kinematics_motion`].
    pub fn body_velocity(&self, i: usize) -> Option<&Motion> {
        self.velocity.get(i)
    }

    /// Spatial acceleration of body `i` (body frame) from the last
    /// [`super::forward_kinematics_motion`].
    pub fn body_acceleration(&self, i: usize) -> Option<&Motion> {
        self.acceleration.get(i)
    }

    /// World placements of all frames from the last [`super::frame_placements`].
    pub fn world_from_frames(&self) -> &[Pose3] {
        &self.world_from_frame
    }

    /// The CoM from the last centroidal algorithm.
    pub fn com(&self) -> &Com {
        &self.com
    }

    /// Centroidal momentum and rate from the last [`super::centroidal_momentum_rate`].
    pub fn centroidal(&self) -> &Centroidal {
        &self.centroidal
    }

    /// The last multibody ZMP.
    pub fn zmp(&self) -> &Zmp {
        &self.zmp
    }

    /// Joint torques from the last [`super::inverse_dynamics()`].
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// Contact wrenches from the last [`super::inverse_dynamics()`].
    pub fn contact(&self) -> &ContactWrenches {
        &self.contact
    }

    /// Whether this data was sized for `model` (used by debug assertions).
    pub fn fits(&self, model: &Model) -> bool {
        self.world_from_body.len() == model.nbodies()
            && self.world_from_frame.len() == model.frames.len()
    }
}

impl Model {
    /// A [`Data`] sized for this model.
    pub fn create_data(&self) -> Data {
        Data::new(self)
    }
}
