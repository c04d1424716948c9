//! From the floor up the edge with the robot's own sensors (issue 16): the σ_S = 8 robot on the
//! residential stair transfers from its floor perch onto the edge at α = 164° (the paper's
//! gripping edge, μ = 0.8 on the floor, the belt's friction from the edge's normal force), lifts
//! the perch 2 cm, holds it 1 s, then climbs a path to the main job's α* = 150° and up it to the
//! tread's end in MOVE_S seconds, over seeds 1..=SEEDS (the Kalman filter). Prints each failure
//! and the completion rate: what `crates/sb-sim/tests/floor_edge_transfer.rs` quotes.
//!
//!   cargo run --release --example floor_climb_rates [MOVE_S=50] [SEEDS=10] [A_S=0.06]

use switchblade::model::stair::Stair;
use switchblade::model::Params;
use switchblade::sim::closed_loop::Sensing;
use switchblade::sim::floating::transfer::{AfterHandover, Recording, TransferPose, fly_transfer, transfer_settings};
use switchblade::sim::scenario::{Kind, Scenario};
use switchblade::sim::sensors::SensorSettings;
use switchblade::sim::transfer_scenario::{CLIMB_SETTLE, TransferScenario, climb_path, transfer_plant};

fn main() -> Result<(), String> {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, default: f64| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(default);
    let (move_time, seeds, a_s) = (arg(1, 50.0), arg(2, 10.0) as u64, arg(3, 0.06));
    let mut b = Params::<f64>::builder();
    b.sigma_s = 8.0;
    let p = b.build().map_err(|e| e.to_string())?;
    let stair = Stair::<f64>::residential();
    let plant = transfer_plant(p, &stair, 1e6);
    let pose = TransferPose::new(&p, &stair, 164f64.to_radians()).map_err(|e| e.to_string())?;
    let main = Scenario { params: b, ..Scenario::preset(Kind::Climb) };
    let (_, w1) = main.manifold_path(&p)?.w_range();
    let alpha = main.alpha;
    // The path `switchblade transfer --climb` flies.
    let s = TransferScenario { params: b, climb: Some(move_time), ..TransferScenario::default() };
    let path = climb_path(&s, &p, &pose)?;
    let (_, b_s, a_t, b_t) = AfterHandover::LIFTED.compensator;
    let after = AfterHandover { path: Some(path), settle: CLIMB_SETTLE, move_time, compensator: (a_s, b_s, a_t, b_t), ..AfterHandover::LIFTED };
    let mut reached = 0;
    for seed in 1..=seeds {
        let sensing = Sensing::Models(SensorSettings { seed, ..Default::default() });
        let (run, phase) = fly_transfer(&plant, &pose, transfer_settings(&p, 3.0, 1.0, 10.0), after, move_time + 10.0, sensing, Recording::memory())?;
        let last = run.trace.q.last().ok_or("an empty trace")?;
        if run.end.completed() && (last[0] - w1).abs() < 0.01 && (last[2] - alpha).abs() < 0.02 {
            reached += 1;
        } else {
            println!("seed {seed}: {} ({phase:?}; w {:.4} of {w1:.4}, alpha {:.2} deg)", run.end, last[0], last[2].to_degrees());
        }
    }
    println!("{move_time} s climb, a_S {a_s}: {reached}/{seeds} reached the tread's end");
    Ok(())
}
