//! Vertices of a mesh file, for the bounding box of a foot: STL (binary or ASCII), Wavefront
//! OBJ and COLLADA (`.dae`: the `<float_array>`s of positions, scaled by `<unit meter>` and a
//! uniform node scale, turned from `Y_UP`; other node transforms are not applied).

use std::path::{Path, PathBuf};

use crate::math::Vec3;

/// The largest mesh file read (bytes): 64 MiB, far above a foot's.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Where a URDF mesh `filename` is on disk: a plain or `file://` path relative to the URDF's
/// directory, or `package://PKG/REST` found as `A/REST` or `A/PKG/REST` for an ancestor `A` of
/// the URDF's directory (a ROS package tree, or example-robot-data's share directory).
pub(crate) fn resolve(filename: &str, urdf_dir: &Path) -> Option<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, rest) = rest.split_once('/')?;
        return urdf_dir.ancestors().find_map(|a| {
            [a.join(rest), a.join(package).join(rest)]
                .into_iter()
                .find(|p| p.is_file())
        });
    }
    let plain = filename.strip_prefix("file://").unwrap_or(filename);
    let path = urdf_dir.join(plain);
    path.is_file().then_some(path)
}

/// The vertices of the mesh at `path` (in the mesh's units, unscaled by the URDF), or the
/// reason it cannot be read.
pub(crate) fn vertices(path: &Path) -> Result<Vec<Vec3>, String> {
    let len = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if len > MAX_MESH_BYTES {
        return Err(format!("{len} bytes, more than {MAX_MESH_BYTES}"));
    }
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let points = match ext.as_str() {
        "stl" => stl(&bytes)?,
        "obj" => obj(&String::from_utf8_lossy(&bytes)),
        "dae" => dae(&String::from_utf8_lossy(&bytes)),
        other => return Err(format!("unknown mesh format '.{other}'")),
    };
    if points.is_empty() || !points.iter().all(|p| p.iter().all(|x| x.is_finite())) {
        return Err("no finite vertex read".to_owned());
    }
    Ok(points)
}

fn stl(bytes: &[u8]) -> Result<Vec<Vec3>, String> {
    // Binary: 80-byte header, u32 count, 50 bytes per triangle (a normal, three vertices).
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * count {
            let f = |at: usize| {
                f64::from(f32::from_le_bytes([
                    bytes[at],
                    bytes[at + 1],
                    bytes[at + 2],
                    bytes[at + 3],
                ]))
            };
            let mut points = Vec::with_capacity(3 * count);
            for t in 0..count {
                for v in 0..3 {
                    let at = 84 + 50 * t + 12 + 12 * v;
                    points.push(Vec3::new(f(at), f(at + 4), f(at + 8)));
                }
            }
            return Ok(points);
        }
    }
    let text = String::from_utf8_lossy(bytes);
    let points: Vec<Vec3> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .filter_map(three)
        .collect();
    if points.is_empty() {
        return Err("neither a binary STL (size mismatch) nor an ASCII one".to_owned());
    }
    Ok(points)
}

fn three(s: &str) -> Option<Vec3> {
    let mut it = s.split_whitespace().map(str::parse::<f64>);
    Some(Vec3::new(
        it.next()?.ok()?,
        it.next()?.ok()?,
        it.next()?.ok()?,
    ))
}

fn obj(text: &str) -> Vec<Vec3> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("v "))
        .filter_map(three)
        .collect()
}

fn dae(text: &str) -> Vec<Vec3> {
    let meter = text
        .find("<unit ")
        .and_then(|at| {
            let tag = &text[at..at + text[at..].find('>')?];
            let v = tag.split("meter=").nth(1)?;
            v.trim_start_matches(['"', '\''])
                .split(['"', '\''])
                .next()?
                .parse::<f64>()
                .ok()
        })
        .unwrap_or(1.0);
    // A uniform node scale shared by every node (Romeo's 0.01); other node transforms are
    // not applied.
    let scales: Vec<Option<f64>> = text
        .match_indices("<scale")
        .map(|(at, _)| {
            let open_end = at + text[at..].find('>')?;
            let close = open_end + text[open_end..].find('<')?;
            let v: Vec<f64> = text[open_end + 1..close]
                .split_whitespace()
                .filter_map(|v| v.parse().ok())
                .collect();
            (v.len() == 3 && v[0] == v[1] && v[1] == v[2]).then_some(v[0])
        })
        .collect();
    let node_scale = match scales.first() {
        Some(Some(first)) if scales.iter().all(|s| *s == Some(*first)) => *first,
        _ => 1.0,
    };
    let meter = meter * node_scale;
    // `<up_axis>Y_UP</up_axis>`: the file's y is up; in z-up axes (x, y, z) -> (x, -z, y).
    let y_up = text.contains("<up_axis>Y_UP</up_axis>");
    let mut points = Vec::new();
    let mut from = 0;
    while let Some(at) = text[from..].find("<float_array").map(|p| from + p) {
        let Some(open_end) = text[at..].find('>').map(|p| at + p) else {
            break;
        };
        let Some(close) = text[open_end..]
            .find("</float_array>")
            .map(|p| open_end + p)
        else {
            break;
        };
        let tag = text[at..open_end].to_ascii_lowercase();
        if tag.contains("position") {
            let values: Vec<f64> = text[open_end + 1..close]
                .split_whitespace()
                .filter_map(|v| v.parse().ok())
                .collect();
            points.extend(values.chunks_exact(3).map(|c| {
                if y_up {
                    Vec3::new(c[0], -c[2], c[1]) * meter
                } else {
                    Vec3::new(c[0], c[1], c[2]) * meter
                }
            }));
        }
        from = close;
    }
    points
}
