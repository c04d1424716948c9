//! The floor → edge transfer's statics (issue 16, `sb_sim::floating::transfer`): standing on two
//! contacts at the climb's start pose w_S(α) of the residential stair, at rest, u₂ holds the
//! chassis and u₁ squeezes the assembly between the idler and the edge. Prints, along the
//! chassis swing, the u₁ interval that keeps both contacts closed and within friction, and the
//! u₁ where the idler lets go.
//!
//!   cargo run --release --example transfer_statics [MU_EDGE] [SIGMA_S] [ALPHA_DEG,...]

use switchblade::model::stair::Stair;
use switchblade::model::Params;
use switchblade::sim::floating::FloatingPlant;
use switchblade::sim::floating::transfer::{TransferPose, two_contact_statics};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mu_edge: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(1e6);
    let mut b = Params::<f64>::builder();
    if let Some(s) = a.get(2).and_then(|s| s.parse().ok()) {
        b.sigma_s = s;
    }
    let p = b.build().expect("a valid sigma_S");
    let alphas: Vec<f64> = a.get(3).map_or(vec![130.0, 140.0, 150.0, 160.0, 164.0], |s| s.split(',').filter_map(|x| x.parse().ok()).collect());
    let stair = Stair::<f64>::residential();
    let mut plant = FloatingPlant::new(p);
    plant.terrain.floor = Some(p.rho() - stair.rise);
    plant.model.mu_edge = mu_edge;
    println!("mu_edge {mu_edge}, mu_floor {}, sigma_S {}", plant.model.mu_floor, p.sigma_s());
    for alpha_deg in alphas {
        let pose = match TransferPose::new(&p, &stair, alpha_deg.to_radians()) {
            Ok(pose) => pose,
            Err(e) => {
                println!("alpha {alpha_deg}: {e}");
                continue;
            }
        };
        println!(
            "alpha {alpha_deg}: w_S {:.4} m, floor perch theta {:.1} deg, edge perch theta* {:.1} deg, u* ({:.3}, {:.3})",
            pose.w,
            pose.theta_floor.to_degrees(),
            pose.edge.theta.to_degrees(),
            pose.edge.u[0],
            pose.edge.u[1]
        );
        for k in 0..=8 {
            let theta = pose.theta_floor + (pose.edge.theta - pose.theta_floor) * f64::from(k) / 8.0;
            let Some(s) = two_contact_statics(&plant, &pose, theta) else { continue };
            let (lo, hi) = s.u1_range;
            println!(
                "  theta {:6.1} deg: u2 {:+.3}, u1 in [{lo:+.3}, {hi:+.3}] {}, idler lets go at u1 {:+.3}",
                theta.to_degrees(),
                s.u2,
                if lo <= hi { "ok" } else { "none" },
                s.unload_u1
            );
        }
    }
}
