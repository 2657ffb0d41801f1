//! Helpers shared by the stage-1 integration tests (included with `#[path]`).
#![allow(dead_code)]

use gait_core::stage1::{Phase, Stage1Config, Stage1Plan, WalkCommand};

/// The paper's regular walk.
pub fn regular() -> (Stage1Config, WalkCommand) {
    (
        Stage1Config::default(),
        WalkCommand::uniform(14, 0.15, 0.19, 0.082),
    )
}

/// Corners of a sole centred at `(x, y)`.
fn sole(cfg: &Stage1Config, x: f64, y: f64) -> [[f64; 2]; 4] {
    let (a, b) = (0.5 * cfg.sole_length, 0.5 * cfg.sole_width);
    [
        [x - a, y - b],
        [x + a, y - b],
        [x + a, y + b],
        [x - a, y + b],
    ]
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Convex hull (counter-clockwise) by the monotone chain.
fn hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|p, q| p.partial_cmp(q).expect("finite"));
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Signed distance-like margin of `p` inside the convex polygon (negative = outside).
fn margin(poly: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let mut m = f64::INFINITY;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        m = m.min(cross(a, b, p) / len);
    }
    m
}

/// Smallest margin of the ZMP reference inside the support polygon over the plan (m).
pub fn zmp_margin(cfg: &Stage1Config, plan: &Stage1Plan) -> (f64, usize) {
    let mut worst = (f64::INFINITY, 0);
    for i in 0..plan.len() {
        let (l, r) = (plan.left_foot[i], plan.right_foot[i]);
        let mut pts = Vec::new();
        if plan.phase[i] != Phase::RightSupport {
            pts.extend(sole(cfg, l.x, l.y));
        }
        if plan.phase[i] != Phase::LeftSupport {
            pts.extend(sole(cfg, r.x, r.y));
        }
        let m = margin(&hull(pts), plan.zmp_ref[i]);
        if m < worst.0 {
            worst = (m, i);
        }
    }
    worst
}

/// The piece of a pivot schedule active at `t`.
pub fn segment_at(segs: &[gait_core::stage1::PivotSegment], t: f64) -> usize {
    let mut i = 0;
    while i + 1 < segs.len() && segs[i + 1].start <= t {
        i += 1;
    }
    i
}
