//! Designs the LQI controller at the horizontal equilibrium (§III-D/E) and the five-point gain
//! schedule of a climb at α* = 150° (§III-F), and prints the gains and closed-loop poles.
//!
//! Run: `cargo run --example design`

use nalgebra::DMatrix;
use switchblade::control::schedule::PAPER_POINTS;
use switchblade::control::{Climb, DesignSettings, NormRule, design, schedule};
use switchblade::model::{Params, horizontal_equilibrium};

fn main() {
    let p = Params::<f64>::switchblade();
    let settings = DesignSettings::default();
    let e = horizontal_equilibrium(&p).expect("the horizontal equilibrium exists for Table I");
    let d = match design(&p, &e, &settings) {
        Ok(d) => d,
        Err(err) => {
            eprintln!("design failed: {err}");
            std::process::exit(1);
        }
    };
    println!("Horizontal equilibrium, paper convention u~ = K xbar, columns (phi alpha theta phid alphad thetad xi1 xi2):");
    for r in 0..2 {
        let row: Vec<String> = (0..8).map(|c| format!("{:8.4}", d.k_paper()[(r, c)])).collect();
        println!("  [{} ]", row.join(""));
    }
    let closed = d.discrete.f - d.discrete.g * d.lqr.k;
    let mut moduli: Vec<f64> =
        DMatrix::from_column_slice(8, 8, closed.as_slice()).complex_eigenvalues().iter().map(|z| z.norm()).collect();
    moduli.sort_by(f64::total_cmp);
    let m: Vec<String> = moduli.iter().map(|v| format!("{v:.4}")).collect();
    println!("closed-loop |z|: {}", m.join(" "));
    println!(
        "doubling iterations {}, DARE residual {:.1e}, spectral radius {:.6}",
        d.lqr.iterations, d.dare_residual, d.spectral_radius
    );

    let alpha = 150f64.to_radians();
    let climb = match Climb::new(&p, alpha, 50) {
        Ok(c) => c,
        Err(err) => {
            eprintln!("{err}");
            std::process::exit(1);
        }
    };
    for (name, rule) in [("same weights", NormRule::None), ("constant |K|_F", NormRule::ConstantFrobenius { target: None })] {
        match schedule::<f64, PAPER_POINTS>(&p, &climb, &settings, rule) {
            Ok((_, designs)) => {
                println!("Climb schedule at alpha* = 150 deg, {name}:");
                println!("  {:>7} {:>9} {:>8} {:>8} {:>7} {:>8} {:>8}", "w*", "phi*", "theta*", "|K|_F", "R scale", "radius", "u2*");
                for d in &designs {
                    let eq = d.equilibrium;
                    println!(
                        "  {:>7.4} {:>9.4} {:>8.2} {:>8.3} {:>7.3} {:>8.5} {:>8.4}",
                        eq.w,
                        eq.phi,
                        eq.theta.to_degrees(),
                        d.k_paper().norm(),
                        d.rc[(0, 0)] / settings.weights.r()[(0, 0)],
                        d.spectral_radius,
                        eq.u[1]
                    );
                }
            }
            Err(err) => println!("Climb schedule at alpha* = 150 deg, {name}: {err}"),
        }
    }
}
