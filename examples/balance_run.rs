//! One 10 s closed-loop balance run (design included), for counting instructions with callgrind:
//! `valgrind --tool=callgrind target/release/examples/balance_run models` (or `ideal`, or
//! `floating`: ideal sensors on the floating-base plant held on the edge, issue 16).
//! Instruction counts are repeatable where wall time on a shared machine is not; `scripts/bench`
//! prints them next to criterion's times. Optional: `balance_run MODE N RTOL ATOL` runs N times
//! at other tolerances and prints the best wall time. `SB_EDGE_TIMING=sampled` samples the
//! modelled encoders' angles every 0.5 ms instead of timing their edges at the exact crossings
//! (the default, `sb_sim::edge_timing`).

use switchblade::sim::scenario::{Kind, Scenario, simulate};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let floating = a.get(1).map(String::as_str) == Some("floating");
    let ideal = floating || a.get(1).map(String::as_str) == Some("ideal");
    let n: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut s = Scenario::preset(Kind::Balance);
    s.ideal_sensors = ideal;
    s.floating_base = floating;
    if std::env::var("SB_EDGE_TIMING").as_deref() == Ok("sampled") {
        s.edge_timing = Some(switchblade::sim::edge_timing::EdgeTiming::Sampled);
    }
    if let Some(r) = a.get(3).and_then(|s| s.parse().ok()) {
        s.rtol = r;
    }
    if let Some(r) = a.get(4).and_then(|s| s.parse().ok()) {
        s.atol = r;
    }
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t0 = std::time::Instant::now();
        let o = simulate(&s).expect("the balance scenario runs");
        best = best.min(t0.elapsed().as_secs_f64());
        assert!(o.run.end.completed(), "{}", o.run.end);
        if n == 1 {
            println!("{}: {:?}, {} mode events", o.run.end, o.run.stats, o.run.trace.events.len());
        }
    }
    println!("best of {n}: {:.3} ms", best * 1e3);
}
