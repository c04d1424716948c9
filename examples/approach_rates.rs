//! The approach with the robot's own sensors (issue 16): the σ_S = 8 robot perched on the idler
//! on the residential stair's lower floor, BACK m short of the touch, drives toward the step
//! (the floor perch's Kalman filter), sees the touch from the sprocket's rate, hands over to
//! the transfer (the edge model's filter from there), lifts the edge perch 2 cm and holds it,
//! over seeds 1..=SEEDS. Prints each failure, the touch and hand-over times and the rate: what
//! `crates/sb-sim/tests/floor_edge_transfer.rs` quotes.
//!
//! Also prints the sprocket's chatter while driving (RMS step-to-step change of φ̇ from 0.5 s
//! to the hand-over).
//!
//!   cargo run --release --example approach_rates [SEEDS=10] [BACK=0.02] [DURATION=18] [SPEED=0.01] [CONFIRM=5] [RATIO=0.2] [ARM=20]

use switchblade::control::approach::ApproachPhase;
use switchblade::control::transfer::Phase;
use switchblade::model::Params;
use switchblade::model::stair::Stair;
use switchblade::sim::closed_loop::Sensing;
use switchblade::sim::floating::plant::EDGE;
use switchblade::sim::floating::transfer::{
    AfterHandover, ApproachStart, Recording, TransferPose, fly_approach, transfer_settings,
};
use switchblade::sim::sensors::SensorSettings;
use switchblade::sim::transfer_scenario::transfer_plant;

fn main() -> Result<(), String> {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, default: f64| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(default);
    let (seeds, back, duration) = (arg(1, 10.0) as u64, arg(2, 0.02), arg(3, 18.0));
    let mut b = Params::<f64>::builder();
    b.sigma_s = 8.0;
    let p = b.build().map_err(|e| e.to_string())?;
    let stair = Stair::<f64>::residential();
    let plant = transfer_plant(p, &stair, 1e6);
    let pose = TransferPose::new(&p, &stair, 164f64.to_radians())?;
    let lifted = switchblade::model::equilibrium::equilibrium_at_w(
        &p,
        pose.w + AfterHandover::LIFTED.lift,
        pose.alpha,
    )
    .map_err(|e| e.to_string())?;
    let mut start = ApproachStart {
        back,
        ..ApproachStart::DEFAULT
    };
    start.speed = arg(4, start.speed);
    start.settings.confirm = arg(5, f64::from(start.settings.confirm)) as u32;
    start.settings.ratio = arg(6, start.settings.ratio);
    start.settings.arm = arg(7, f64::from(start.settings.arm)) as u32;
    let mut held = 0;
    for seed in 1..=seeds {
        let sensing = Sensing::Models(SensorSettings {
            seed,
            ..Default::default()
        });
        let (run, approach, phase, handed) = fly_approach(
            &plant,
            &pose,
            start,
            transfer_settings(&p, 3.0, 1.0, 10.0),
            AfterHandover::LIFTED,
            duration,
            sensing,
            Recording::memory(),
        )?;
        let last = run.trace.q.last().ok_or("an empty trace")?;
        let touch = run.stair.and_then(|r| r.first_touchdown[EDGE]);
        let ok = run.end.completed()
            && approach == ApproachPhase::Handed
            && phase == Phase::Balance
            && (last[0] - lifted.w).abs() < 0.005
            && (last[2] - pose.alpha).abs() < 0.02;
        held += usize::from(ok);
        // The sprocket's chatter while driving: RMS of the step-to-step change of φ̇ from 0.5 s to the hand-over.
        let (mut sum, mut n) = (0.0, 0);
        let upto = handed
            .map_or(run.trace.qd.len(), |t| (t / 0.01) as usize)
            .min(run.trace.qd.len());
        for k in 51..upto {
            let d = run.trace.qd[k][1] - run.trace.qd[k - 1][1];
            sum += d * d;
            n += 1;
        }
        let chatter = (sum / n.max(1) as f64).sqrt();
        // How far α̂ wanders from the perch's α* while driving, before the touch.
        let until = touch.map_or(0, |t| ((t / 0.01) as usize).min(run.trace.q.len()));
        let wander = (100..until).map(|k| (run.trace.x_hat[k][1] - pose.alpha).abs()).fold(0.0f64, f64::max).to_degrees();
        // The state where the approach hands over: α against the design's, α̂'s error.
        let at = handed.map(|th| {
            let k = ((th / 0.01).round() as usize).min(run.trace.q.len() - 1);
            ((run.trace.q[k][2] - pose.alpha).to_degrees(), (run.trace.x_hat[k][1] - run.trace.q[k][2]).to_degrees())
        });
        println!(
            "seed {seed:3}: {} ({}); touch {touch:.2?} s, handed {handed:.2?} s ({approach:?}, transfer {phase:?}); at the hand-over alpha - alpha_design, alpha-hat error {at:+.3?} deg; end w {:.4} (perch {:.4}), alpha {:.2} deg; chatter {chatter:.3} rad/s; alpha-hat wander before the touch {wander:.3} deg",
            if ok { "held  " } else { "FAILED" },
            run.end,
            last[0],
            lifted.w,
            last[2].to_degrees()
        );
    }
    println!("approach {back} m, {duration} s: {held}/{seeds} held the lifted perch");
    Ok(())
}
