//! Prints the augmented preview system, its Riccati solution and the gains as JSON, for a
//! cross-check against `scipy.linalg.solve_discrete_are` (`tests/test_riccati_scipy.py`).
//!
//! ```text
//! cargo run --release -q -p gait-core --example preview_dump -- <dt> <z> <qe> <qx> <r> <horizon>
//! ```
//!
//! `qx` is a scalar: `Qx = qx I`. Output keys: `A`, `B`, `Q`, `R`, `P` (matrices as lists
//! of rows), `Gi`, `Gx`, `Gp`, plus `residual`, `iterations`, `spectral_radius`,
//! `tail_abs_sum`, `Gp_sum_infinite`.

use gait_core::preview::{PreviewConfig, PreviewGains};
use nalgebra::Matrix4;
use serde_json::{json, Value};
use std::process::ExitCode;

fn rows(m: &Matrix4<f64>) -> Value {
    Value::from(
        (0..4)
            .map(|i| (0..4).map(|j| m[(i, j)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
    )
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parsed: Result<Vec<f64>, _> = args.iter().map(|a| a.parse::<f64>()).collect();
    let values = match parsed {
        Ok(v) if v.len() == 6 => v,
        _ => {
            eprintln!("usage: preview_dump <dt> <z> <qe> <qx> <r> <horizon>");
            return ExitCode::from(2);
        }
    };
    let config = PreviewConfig {
        dt: values[0],
        com_height: values[1],
        qe: values[2],
        r: values[4],
        horizon: values[5],
        ..PreviewConfig::default()
    }
    .with_qx_scalar(values[3]);
    let gains = match PreviewGains::new(&config) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let (a, b, q, r) = gains.augmented_system();
    let gx = gains.g_x();
    let out = json!({
        "A": rows(&a),
        "B": b.iter().copied().collect::<Vec<f64>>(),
        "Q": rows(&q),
        "R": r,
        "P": rows(&gains.riccati()),
        "Gi": gains.g_i(),
        "Gx": [gx[0], gx[1], gx[2]],
        "Gp": gains.g_p(),
        "gravity": config.gravity,
        "residual": gains.residual(),
        "iterations": gains.riccati_iterations(),
        "spectral_radius": gains.spectral_radius(),
        "tail_abs_sum": gains.tail_abs_sum(),
        "Gp_sum_infinite": gains.g_p_sum_infinite(),
    });
    println!("{out}");
    ExitCode::SUCCESS
}
