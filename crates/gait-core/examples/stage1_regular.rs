//! Plans the paper's regular walk (14 steps of 0.15 m, width 0.19 m, apex velocity 0.082 m/s,
//! CoM at 0.8 m, 10 ms samples) and prints its samples as CSV on stdout, for a top-view plot
//! (Fig. 3 of the paper). A summary and a rough planning time go to stderr.
//!
//! `cargo run --release -p gait-core --example stage1_regular > regular.csv`

use gait_core::stage1::{Planner, Stage1Config, Stage1Plan, WalkCommand};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let config = Stage1Config::default();
    let planner = Planner::new(config)?;
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    let plan = planner.plan(&command)?;

    println!("t,com_x,com_y,left_x,left_y,left_z,right_x,right_y,right_z,zmp_x,zmp_y,phase");
    for i in 0..plan.len() {
        let (c, l, r, z) = (
            plan.com[i],
            plan.left_foot[i],
            plan.right_foot[i],
            plan.zmp_ref[i],
        );
        println!(
            "{:.3},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:?}",
            plan.t[i], c.x, c.y, l.x, l.y, l.z, r.x, r.y, r.z, z[0], z[1], plan.phase[i]
        );
    }

    let mut reused = Stage1Plan::with_capacity(plan.len(), command.steps.len());
    let runs = 200;
    let start = Instant::now();
    for _ in 0..runs {
        planner.plan_into(std::hint::black_box(&command), &mut reused)?;
    }
    let per_plan = start.elapsed().as_secs_f64() / runs as f64;

    let mid = &plan.steps[command.steps.len() / 2];
    eprintln!("duration {:.3} s, {} samples", plan.duration, plan.len());
    eprintln!(
        "steady T_ss {:.4} s, x_acc {:.4} m, x_dec {:.4} m, r {:.4}",
        mid.t_ss, mid.x_acc, mid.x_dec, mid.r
    );
    eprintln!(
        "start/stop ZMP shift {:.4} / {:.4} m, clamps {}",
        plan.start_zmp_shift,
        plan.stop_zmp_shift,
        plan.clamps.len()
    );
    for (j, s) in plan.steps.iter().enumerate() {
        eprintln!(
            "step {j:2} {:?}: t_ss {:.4} exchange {:.4} apex {:?} x_acc {:.4} x_dec {:.4} r {:.4}",
            s.kind, s.t_ss, s.exchange_time, s.apex_time, s.x_acc, s.x_dec, s.r
        );
    }
    eprintln!(
        "planning time {:.1} us per plan (plan_into, reused buffers)",
        per_plan * 1e6
    );
    Ok(())
}
