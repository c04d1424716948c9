//! Prints the horizontal equilibrium of §III-D with its mass matrix, and the equilibrium
//! manifold a climb would follow at α* = 150°: the README's main job until the simulator lands.
//!
//! Run: `cargo run --example equilibrium`

use switchblade::model::equilibrium::equilibrium_at_w;
use switchblade::model::{Params, horizontal_equilibrium, mass_matrix};

fn main() {
    let p = Params::<f64>::switchblade();
    let e = match horizontal_equilibrium(&p) {
        Ok(e) => e,
        Err(err) => {
            eprintln!("error: {err}");
            std::process::exit(1);
        }
    };
    println!("Table I robot, horizontal equilibrium (alpha* = theta* = pi/2):");
    println!("  w*     = {:.6} m", e.w);
    println!("  phi*   = {:.6} rad", e.phi);
    println!("  alpha* = {:.6} rad, theta* = {:.6} rad", e.alpha, e.theta);
    println!("  u*     = ({:.6}, {:.6})", e.u[0], e.u[1]);
    println!("M(q*) [kg, kg m, kg m^2], q = (w, phi, alpha, theta):{}", mass_matrix(&p, &e.coords()));
    println!("Climbing manifold at alpha* = 150 deg (eqs 15-17):");
    println!("  {:>8} {:>10} {:>10} {:>9} {:>9}", "w* [m]", "phi* [rad]", "theta*[deg]", "u1*", "u2*");
    let alpha = 150f64.to_radians();
    for i in 0..=6 {
        let w = p.tread_length() * f64::from(i) / 6.0;
        match equilibrium_at_w(&p, w, alpha) {
            Ok(e) => println!(
                "  {:>8.4} {:>10.4} {:>10.2} {:>9.4} {:>9.4}",
                e.w,
                e.phi,
                e.theta.to_degrees(),
                e.u[0],
                e.u[1]
            ),
            Err(err) => println!("  {w:>8.4}  unreachable: {err}"),
        }
    }
}
