//! The work–precision diagram of the simulator (issue 13): the 10 s closed-loop balance run with
//! ideal sensors at a range of Dormand–Prince tolerances, each against a reference run at
//! rtol 1e-12, atol 1e-15. Prints, per tolerance pair: accepted steps, right-hand-side and
//! event-function evaluations, the best wall time of `--repeat` runs, the largest deviation from
//! the reference on the control grid (angles, w, rates), the energy-balance residual, whether the
//! mode switches are the reference's, and Table II's RMS tread error.
//!
//! `cargo run --release --example work_precision [-- --repeat 20 --scenario balance|climb]`

use std::time::Instant;

use switchblade::sim::scenario::{Kind, Outcome, Scenario, simulate};

fn run(s: &Scenario, repeat: usize) -> (Outcome, f64) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let o = simulate(s).expect("the scenario runs");
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(o);
    }
    (out.expect("at least one run"), best)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let repeat: usize = value("--repeat").and_then(|v| v.parse().ok()).unwrap_or(20);
    let kind = match value("--scenario").as_deref() {
        Some("climb") => Kind::Climb,
        Some("descend") => Kind::Descend,
        Some("traverse") => Kind::Traverse,
        _ => Kind::Balance,
    };
    let mut s = Scenario::preset(kind);
    s.ideal_sensors = true;
    s.rtol = 1e-12;
    s.atol = 1e-15;
    let (reference, _) = run(&s, 1);
    let rt = &reference.run.trace;
    println!("{} with ideal sensors; reference rtol 1e-12, atol 1e-15: {} steps, {} switches, end {}",
        kind.name(), reference.run.stats.steps, rt.switches(), reference.run.end);
    println!("| rtol | atol | steps | RHS evals | event evals | wall (best of {repeat}) | max dev. angles [rad] | w [m] | rates [rad/s] | energy residual [J] | switches | RMS tread error |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (rtol, atol) in [(1e-6, 1e-9), (1e-7, 1e-10), (1e-8, 1e-11), (1e-9, 1e-12), (1e-10, 1e-13), (1e-11, 1e-14)] {
        s.rtol = rtol;
        s.atol = atol;
        let (o, wall) = run(&s, repeat);
        let t = &o.run.trace;
        let n = t.q.len().min(rt.q.len());
        let (mut da, mut dw, mut dr) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            dw = dw.max((t.q[i][0] - rt.q[i][0]).abs());
            for j in 1..4 {
                da = da.max((t.q[i][j] - rt.q[i][j]).abs());
                dr = dr.max((t.qd[i][j] - rt.qd[i][j]).abs());
            }
        }
        let same = t.events.len() == rt.events.len()
            && t.events.iter().zip(&rt.events).all(|(a, b)| a.mode == b.mode && a.kind == b.kind);
        println!(
            "| {rtol:.0e} | {atol:.0e} | {} | {} | {} | {:.3} ms | {da:.1e} | {dw:.1e} | {dr:.1e} | {:.1e} | {} {} | {:.4} |",
            o.run.stats.steps,
            o.run.stats.rhs_evals,
            o.run.stats.event_evals,
            wall * 1e3,
            t.energy_residual(),
            t.switches(),
            if same { "(same)" } else { "(differ)" },
            t.table_two().rms_tread_error
        );
    }
}
