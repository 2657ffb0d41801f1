//! A derived description written as TOML (the format of `description.rs`), which
//! [`RobotDescription::from_toml_str`] reads back to the same values: floats are written in
//! Rust's shortest round-trip form.

use std::fmt::Write;

use super::Derived;
use crate::robot::RobotDescription;

fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn float(x: f64) -> String {
    // `{:?}` is the shortest text that parses back to the same f64 and keeps a `.0`.
    format!("{x:?}")
}

fn floats(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| float(x)).collect();
    format!("[{}]", items.join(", "))
}

fn strings(xs: &[String]) -> String {
    let items: Vec<String> = xs.iter().map(|x| string(x)).collect();
    format!("[{}]", items.join(", "))
}

impl Derived {
    /// The description as TOML; `urdf` is written as given (a path relative to where the TOML
    /// will be, or absolute), and the notes as comments.
    pub fn to_toml(&self, urdf: &str) -> String {
        let d: &RobotDescription = &self.description;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# gait description derived from {urdf} by `gait describe`."
        );
        for (value, how) in &self.notes {
            let _ = writeln!(s, "# {value}: {how}");
        }
        let _ = writeln!(s, "name = {}", string(&d.name));
        let _ = writeln!(s, "urdf = {}", string(urdf));
        let _ = writeln!(s, "base_link = {}", string(&d.base_link));
        let f = &d.feet;
        let _ = writeln!(s, "\n[feet]");
        let _ = writeln!(s, "left_sole = {}", string(&f.left_sole));
        let _ = writeln!(s, "right_sole = {}", string(&f.right_sole));
        let _ = writeln!(s, "sole_length = {}", float(f.sole_length));
        let _ = writeln!(s, "sole_width = {}", float(f.sole_width));
        let _ = writeln!(s, "\n[legs]");
        let _ = writeln!(s, "left = {}", strings(&d.legs.left));
        let _ = writeln!(s, "right = {}", strings(&d.legs.right));
        if !d.arms.left.is_empty() || !d.arms.right.is_empty() {
            let _ = writeln!(s, "\n[arms]");
            let _ = writeln!(s, "left = {}", strings(&d.arms.left));
            let _ = writeln!(s, "right = {}", strings(&d.arms.right));
        }
        if let Some(h) = &d.hands {
            let _ = writeln!(
                s,
                "\n[hands]\nleft = {}\nright = {}",
                string(&h.left),
                string(&h.right)
            );
        }
        let n = &d.nominal;
        let _ = writeln!(s, "\n[nominal]");
        let _ = writeln!(s, "foot_separation = {}", float(n.foot_separation));
        let _ = writeln!(s, "com_height = {}", float(n.com_height));
        let _ = writeln!(s, "\n[nominal.joints]");
        for (name, angle) in &n.joints {
            let _ = writeln!(s, "{} = {}", string(name), float(*angle));
        }
        let l = &d.limits;
        let _ = writeln!(s, "\n[limits]");
        let _ = writeln!(s, "max_stride = {}", float(l.max_stride));
        let _ = writeln!(s, "min_step_width = {}", float(l.min_step_width));
        let _ = writeln!(s, "max_step_width = {}", float(l.max_step_width));
        if let Some(t) = l.max_turn {
            let _ = writeln!(s, "max_turn = {}", float(t));
        }
        let fr = &d.frames;
        if fr.base_rpy.is_some() || !fr.add.is_empty() {
            let _ = writeln!(s, "\n[frames]");
            if let Some(rpy) = fr.base_rpy {
                let _ = writeln!(s, "base_rpy = {}", floats(&rpy));
            }
            for (name, frame) in &fr.add {
                let _ = writeln!(s, "\n[frames.add.{}]", string(name));
                let _ = writeln!(s, "parent = {}", string(&frame.parent));
                let _ = writeln!(s, "xyz = {}", floats(&frame.xyz));
                let _ = writeln!(s, "rpy = {}", floats(&frame.rpy));
            }
        }
        s
    }
}
