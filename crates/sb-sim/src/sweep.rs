//! Sweeps: many scenarios run on a rayon pool, each kept only as its summary, so a study of
//! thousands of runs uses the memory of one. A point whose settings are invalid (or whose design
//! fails) is marked with its error; every other point still returns. Results do not depend on
//! the number of threads: each run is independent and seeded by its own settings.

use rayon::prelude::*;

use crate::scenario::{Recording, Scenario, simulate_recorded};
use crate::trace::Retention;

/// What a sweep keeps of one run: the summary statistics of the CLI's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The run completed without a fall.
    pub completed: bool,
    /// Why the run ended.
    pub end: String,
    /// Simulated time reached \[s\].
    pub t_end: f64,
    /// RMS of (φ − α) − (φ* − α*) \[rad\] (Table II).
    pub rms_tread_error: f64,
    /// RMS of φ̇ − α̇ \[rad/s\].
    pub rms_tread_rate: f64,
    /// RMS of u₁.
    pub rms_u1: f64,
    /// Largest |u₁|, |u₂|.
    pub peak_u: [f64; 2],
    /// Mode switches.
    pub switches: usize,
    /// Energy-balance residual \[J\].
    pub energy_residual: f64,
    /// Integrator steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

/// Runs one scenario and keeps its summary (the trace keeps only its latest instant).
///
/// # Errors
/// The scenario's error message (invalid settings, infeasible design).
pub fn summarize(s: &Scenario) -> Result<Summary, String> {
    let o = simulate_recorded(s, &mut |_| {}, Recording { log: None, retention: Retention::Latest })?;
    let tr = &o.run.trace;
    let t2 = tr.table_two();
    Ok(Summary {
        completed: o.run.end.completed(),
        end: o.run.end.to_string(),
        t_end: tr.t.last().copied().unwrap_or(0.0),
        rms_tread_error: t2.rms_tread_error,
        rms_tread_rate: t2.rms_tread_rate,
        rms_u1: t2.rms_u1,
        peak_u: tr.peak_u(),
        switches: tr.switches(),
        energy_residual: tr.energy_residual(),
        steps: o.run.stats.steps,
        rhs_evals: o.run.stats.rhs_evals,
    })
}

/// Runs every scenario on a rayon pool of `threads` threads (`None`: rayon's default, one per
/// core) and returns the results in the order of `scenarios`.
///
/// # Errors
/// The pool could not be built (per-point errors are in the results).
///
/// # Example
/// Four seeds on two threads, one point with an invalid mass:
/// ```
/// use sb_sim::scenario::{Kind, Scenario};
/// let points: Vec<Scenario> = (1..=4)
///     .map(|seed| {
///         let mut s = Scenario::preset(Kind::Balance);
///         s.duration = 0.5;
///         s.seed = seed;
///         if seed == 3 {
///             s.params.m_c = -1.0;
///         }
///         s
///     })
///     .collect();
/// let results = sb_sim::sweep::run(&points, Some(2)).unwrap();
/// assert!(results[2].is_err() && results.iter().filter(|r| r.is_ok()).count() == 3);
/// ```
pub fn run(scenarios: &[Scenario], threads: Option<usize>) -> Result<Vec<Result<Summary, String>>, String> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err("a sweep needs at least one thread".into());
        }
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| format!("cannot start the sweep's thread pool: {e}"))?;
    Ok(pool.install(|| scenarios.par_iter().map(summarize).collect()))
}
