//! Sole geometry: the one place that knows the shape of a sole and where it lies.
//!
//! A sole is a rectangle of [`Sole::length`] along its x axis and [`Sole::width`] along its y
//! axis, centred on the sole frame (`feet.left_sole` / `feet.right_sole` of the description),
//! lying on the ground `z = 0` with its normal up. On the ground it is placed by a
//! [`SolePose`] `(x, y, yaw)`: the sole centre in world coordinates (m) and the sole's heading,
//! a rotation about the world z axis (rad; 0 = the foot points along world x, today's steps).
//!
//! The support polygon ([`support_polygon`]) is the convex hull of the soles in contact:
//! one rectangle in single support, the hull of both in double support. The ZMP of a
//! physically realisable motion lies in it (Vukobratovic's criterion), which is what the
//! tests, the MCAP scene and the plots draw or check. Everything here allocates nothing.

use crate::math::{Iso3, Vec3};
use crate::stage1::Phase;
use nalgebra::Translation3;

/// The size of a sole (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sole {
    /// Along the sole frame's x axis (m).
    pub length: f64,
    /// Along the sole frame's y axis (m).
    pub width: f64,
}

impl Sole {
    /// The sole of a robot description (`feet.sole_length`, `feet.sole_width`).
    pub fn of(description: &crate::robot::RobotDescription) -> Sole {
        Sole {
            length: description.feet.sole_length,
            width: description.feet.sole_width,
        }
    }

    /// The four corners of the sole at `pose` (world x, y; m), counter-clockwise seen from
    /// above, starting at the back right (`-length/2, -width/2` in the sole frame).
    pub fn corners(&self, pose: &SolePose) -> [[f64; 2]; 4] {
        let (hx, hy) = (0.5 * self.length, 0.5 * self.width);
        let (s, c) = pose.yaw.sin_cos();
        // Rotation about z by yaw; at yaw = 0 (c = 1, s = 0) exactly the offsets.
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            .map(|(u, v)| [pose.x + (c * u - s * v), pose.y + (s * u + c * v)])
    }
}

impl Sole {
    /// The gap (m) between the soles at `a` and `b` on the ground: the largest separation of
    /// their projections on the four edge normals (separating-axis theorem for convex
    /// polygons); positive when they are apart (a lower bound of their distance, equal to it
    /// when the closest features are an edge and a point), zero or negative when they touch or
    /// overlap (minus the smallest overlap of the projections).
    pub fn gap(&self, a: &SolePose, b: &SolePose) -> f64 {
        let (ca, cb) = (self.corners(a), self.corners(b));
        let mut gap = f64::NEG_INFINITY;
        for yaw in [a.yaw, b.yaw] {
            let (s, c) = yaw.sin_cos();
            for axis in [[c, s], [-s, c]] {
                let range = |pts: &[[f64; 2]; 4]| {
                    pts.iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            let d = p[0] * axis[0] + p[1] * axis[1];
                            (lo.min(d), hi.max(d))
                        })
                };
                let ((a0, a1), (b0, b1)) = (range(&ca), range(&cb));
                gap = gap.max((b0 - a1).max(a0 - b1));
            }
        }
        gap
    }
}

/// Where a sole lies on the ground: its centre `(x, y)` in world coordinates (m) and its yaw
/// about the world z axis (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolePose {
    /// World x of the sole centre (m).
    pub x: f64,
    /// World y of the sole centre (m).
    pub y: f64,
    /// Heading about world z (rad).
    pub yaw: f64,
}

impl SolePose {
    /// A sole at `(x, y)` heading along world x.
    pub fn new(x: f64, y: f64) -> SolePose {
        SolePose { x, y, yaw: 0.0 }
    }

    /// The sole centred at the ground projection of `position` (a foot reference or a
    /// footstep), heading along world x.
    pub fn at(position: &Vec3) -> SolePose {
        SolePose::new(position.x, position.y)
    }

    /// `world_from_sole`: the sole frame on the ground (`z = 0`, normal up).
    pub fn world_from_sole(&self) -> Iso3 {
        world_from_step(self.x, self.y, self.yaw)
    }
}

/// The placement of a step on the ground, `world_from_sole` of a sole centred at `(x, y)`
/// (m) with heading `yaw` (rad) about world z, on the plane `z = 0`.
pub fn world_from_step(x: f64, y: f64, yaw: f64) -> Iso3 {
    Iso3::from_parts(
        Translation3::new(x, y, 0.0),
        crate::math::yaw_quaternion(yaw),
    )
}

/// A convex polygon of at most eight vertices (two soles), counter-clockwise, no repeated
/// first vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPolygon {
    vertices: [[f64; 2]; 8],
    len: usize,
}

impl SupportPolygon {
    /// The vertices, counter-clockwise seen from above (world x, y; m).
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices[..self.len]
    }

    /// The signed distance (m) of `point` to the polygon's boundary: positive inside (the
    /// distance to the nearest edge line), negative outside (minus the largest distance
    /// beyond an edge line, which equals the Euclidean distance except near a vertex, where
    /// it is smaller), `-inf` for an empty polygon.
    pub fn margin(&self, point: [f64; 2]) -> f64 {
        let v = self.vertices();
        let mut margin = f64::INFINITY;
        for (k, a) in v.iter().enumerate() {
            let b = v[(k + 1) % v.len()];
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let length = ex.hypot(ey);
            if length == 0.0 {
                continue;
            }
            // Left of the edge (inside, counter-clockwise) is positive.
            let d = (ex * (point[1] - a[1]) - ey * (point[0] - a[0])) / length;
            margin = margin.min(d);
        }
        if v.is_empty() {
            f64::NEG_INFINITY
        } else {
            margin
        }
    }

    /// Whether `point` lies in the polygon or within `tolerance` (m) of it.
    pub fn contains(&self, point: [f64; 2], tolerance: f64) -> bool {
        self.margin(point) >= -tolerance
    }
}

/// The support polygon for a contact `phase` with the left and right soles at `left` and
/// `right`: the supporting sole in single support, the convex hull of both in double support.
pub fn support_polygon(
    sole: &Sole,
    phase: Phase,
    left: &SolePose,
    right: &SolePose,
) -> SupportPolygon {
    match phase {
        Phase::LeftSupport => hull(&sole.corners(left)),
        Phase::RightSupport => hull(&sole.corners(right)),
        Phase::DoubleSupport => {
            let mut points = [[0.0; 2]; 8];
            points[..4].copy_from_slice(&sole.corners(left));
            points[4..].copy_from_slice(&sole.corners(right));
            hull(&points)
        }
    }
}

/// The convex hull of up to eight points (Andrew's monotone chain), counter-clockwise,
/// collinear points dropped. More than eight points: only the first eight are used.
pub fn hull(points: &[[f64; 2]]) -> SupportPolygon {
    let n = points.len().min(8);
    let mut sorted = [[0.0; 2]; 8];
    sorted[..n].copy_from_slice(&points[..n]);
    let sorted = &mut sorted[..n];
    sorted.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    // The chain holds at most n + 1 points before the last pop.
    let mut chain = [[0.0; 2]; 9];
    let mut len = 0;
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    // Lower chain left to right, then upper chain right to left; each without its last
    // point (the first of the other).
    for pass in 0..2 {
        let start = len;
        for k in 0..n {
            let p = if pass == 0 {
                sorted[k]
            } else {
                sorted[n - 1 - k]
            };
            while len >= start + 2 && cross(chain[len - 2], chain[len - 1], p) <= 0.0 {
                len -= 1;
            }
            chain[len] = p;
            len += 1;
        }
        len = len.saturating_sub(1);
    }
    if n == 1 {
        // A single point: the chain popped it twice.
        return SupportPolygon {
            vertices: [sorted[0]; 8],
            len: 1,
        };
    }
    let mut vertices = [[0.0; 2]; 8];
    let len = len.min(8);
    vertices[..len].copy_from_slice(&chain[..len]);
    SupportPolygon { vertices, len }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOLE: Sole = Sole {
        length: 0.5,
        width: 0.25,
    };

    #[test]
    fn corners_are_counter_clockwise_and_turn_with_yaw() {
        let c = SOLE.corners(&SolePose::new(1.0, 2.0));
        assert_eq!(
            c,
            [[0.75, 1.875], [1.25, 1.875], [1.25, 2.125], [0.75, 2.125]]
        );
        // A quarter turn: the length now lies along world y.
        let pose = SolePose {
            x: 0.0,
            y: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        };
        let c = SOLE.corners(&pose);
        for (got, want) in c.iter().zip([
            [0.125, -0.25],
            [0.125, 0.25],
            [-0.125, 0.25],
            [-0.125, -0.25],
        ]) {
            assert!((got[0] - want[0]).abs() < 1e-15 && (got[1] - want[1]).abs() < 1e-15);
        }
        // The corners are the sole frame's corners mapped by world_from_sole.
        let pose = SolePose {
            x: 0.3,
            y: -0.1,
            yaw: 0.7,
        };
        let world_from_sole = pose.world_from_sole();
        let p = world_from_sole * nalgebra::Point3::new(0.25, 0.125, 0.0);
        let c = SOLE.corners(&pose)[2];
        assert!((p.x - c[0]).abs() < 1e-15 && (p.y - c[1]).abs() < 1e-15 && p.z == 0.0);
    }

    #[test]
    fn gap_of_rotated_soles() {
        // Side by side 0.4 m apart (centres): a gap of 0.4 - 0.25 = 0.15 m.
        let (a, b) = (SolePose::new(0.0, 0.2), SolePose::new(0.0, -0.2));
        assert!((SOLE.gap(&a, &b) - 0.15).abs() < 1e-15);
        // Overlapping by 0.05 m laterally.
        let b = SolePose::new(0.0, 0.0);
        assert!((SOLE.gap(&SolePose::new(0.0, 0.2), &b) + 0.05).abs() < 1e-15);
        // A quarter turn beside: the turned sole reaches 0.25 m along y from its centre.
        let turned = SolePose {
            x: 0.0,
            y: -0.3,
            yaw: std::f64::consts::FRAC_PI_2,
        };
        assert!((SOLE.gap(&SolePose::new(0.0, 0.0), &turned) - (0.3 - 0.125 - 0.25)).abs() < 1e-12);
        // Toes crossing: two soles in a V whose corners cross though the centres are apart.
        let (l, r) = (
            SolePose {
                x: 0.0,
                y: 0.15,
                yaw: -0.6,
            },
            SolePose {
                x: 0.0,
                y: -0.15,
                yaw: 0.6,
            },
        );
        assert!(SOLE.gap(&l, &r) < 0.0);
        assert!(SOLE.gap(&l, &r) == SOLE.gap(&r, &l));
    }

    #[test]
    fn double_support_is_the_outer_rectangle_of_two_soles_side_by_side() {
        // Binary-exact coordinates: soles 0.5 x 0.25 centred at y = +-0.25.
        let poly = support_polygon(
            &SOLE,
            Phase::DoubleSupport,
            &SolePose::new(0.0, 0.25),
            &SolePose::new(0.0, -0.25),
        );
        assert_eq!(
            poly.vertices(),
            [
                [-0.25, -0.375],
                [0.25, -0.375],
                [0.25, 0.375],
                [-0.25, 0.375]
            ]
        );
        assert_eq!(poly.margin([0.0, 0.0]), 0.25);
        assert_eq!(poly.margin([0.5, 0.0]), -0.25);
        let single = support_polygon(
            &SOLE,
            Phase::LeftSupport,
            &SolePose::new(0.0, 0.25),
            &SolePose::new(0.0, -0.25),
        );
        assert_eq!(single.vertices(), SOLE.corners(&SolePose::new(0.0, 0.25)));
        assert!(!single.contains([0.0, 0.0], 0.1) && single.contains([0.0, 0.0], 0.125));
    }

    #[test]
    fn staggered_soles_give_a_hexagon() {
        let poly = support_polygon(
            &SOLE,
            Phase::DoubleSupport,
            &SolePose::new(0.5, 0.25),
            &SolePose::new(0.0, -0.25),
        );
        assert_eq!(poly.vertices().len(), 6);
        // Convex and counter-clockwise: every turn is to the left.
        let v = poly.vertices();
        for k in 0..v.len() {
            let (a, b, c) = (v[k], v[(k + 1) % v.len()], v[(k + 2) % v.len()]);
            assert!((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0);
        }
        assert!(hull(&[]).vertices().is_empty());
        assert_eq!(hull(&[[1.0, 2.0]]).vertices(), [[1.0, 2.0]]);
    }
}
