//! The estimator study of issue 12: completion rate and tracking of ideal sensors, the paper's
//! chain and the Kalman filter, over IMU-noise seeds × encoder errors on/off, and over plant
//! parameters drawn around the designed robot. `switchblade estimator-table` prints it.
//!
//! A cell is one scenario with one estimator: seeds 1..=n × encoder imperfections off and on
//! (10 %/10°), so 2n runs. A robustness cell runs ideal sensors or the Kalman filter on `draws` plants whose
//! masses, inertias, μ_k, c_T, σ_S, ζ_S and L_C are each drawn uniformly within ±`spread` of the
//! designed value (seeded: draw i uses seed i for both the parameters and the IMU), while the
//! controller and the observer keep the design's parameters. The planned climb
//! ([`planned_climb`]: the σ_S = 8 robot on the planner's path for the default step) and the
//! σ_S = 8 descent ([`strong_descent`]: the Table I robot cannot hold its descent, see [`held`])
//! get the same rows as the presets. A run is counted completed (nothing fell before its end) and
//! held (near its reference at the end). Runs go in parallel on rayon's pool;
//! the result does not depend on the number of threads.

use rayon::prelude::*;
use sb_estim::sensor_model::Rng;

use crate::scenario::{Kind, Scenario, simulate};
use crate::sensors::StateEstimator;

/// How the controller sees the plant in a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sensing {
    /// x̂ = x.
    Ideal,
    /// The modelled sensors through a state estimator.
    Estimator(StateEstimator),
}

impl Sensing {
    /// Column label.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ideal => "ideal sensors",
            Self::Estimator(StateEstimator::Paper) => "paper's chain",
            Self::Estimator(StateEstimator::Kalman) => "Kalman filter",
        }
    }

    /// Sets a scenario to this sensing.
    pub fn apply(self, s: &mut Scenario) {
        match self {
            Self::Ideal => s.ideal_sensors = true,
            Self::Estimator(e) => s.state_estimator = e,
        }
    }
}

/// The parameters drawn in robustness cells (paper names).
pub const DRAWN: [&str; 13] =
    ["m_C", "m_T", "m_S", "J_C", "J_T", "J_S", "J_SM", "J_TM", "mu_k", "c_T", "sigma_S", "zeta_S", "L_C"];

/// One run's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Completed without a fall.
    pub completed: bool,
    /// Why it ended.
    pub end: String,
    /// RMS (φ − α) − (φ* − α*) \[rad\].
    pub rms_tread_error: f64,
    /// RMS φ̇ − α̇ \[rad/s\].
    pub rms_tread_rate: f64,
    /// Peak |u₁|.
    pub peak_u1: f64,
    /// Completed and still near the reference at the last instant ([`held`]).
    pub held: bool,
}

/// Largest |α − α*| at the last instant of a held run \[rad\] (5.7°).
pub const HELD_ALPHA: f64 = 0.1;
/// Largest |θ − θ*| at the last instant of a held run \[rad\].
pub const HELD_THETA: f64 = 0.2;

/// Whether a completed run ends near its reference: |α − α*| ≤ [`HELD_ALPHA`] and
/// |θ − θ*| ≤ [`HELD_THETA`] at the last instant. "Completed" only says that nothing fell before
/// the run's end; a robot still tipping when the hold after its move runs out completes without
/// being held. The Table I descent is one: every point of its path (α* = 150°) lacks the sprocket
/// torque to be held (`crates/sb-sim/tests/estimator.rs`), and it ends 2 s after its move with
/// α ≈ 167° on the way to 180°.
#[must_use]
pub fn held(o: &crate::scenario::Outcome) -> bool {
    let trace = &o.run.trace;
    let (Some(q), Some(x)) = (trace.q.last(), trace.x_ref.last()) else { return false };
    o.run.end.completed() && (q[2] - x[1]).abs() <= HELD_ALPHA && (q[3] - x[2]).abs() <= HELD_THETA
}

/// A cell's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Row label (scenario and variant).
    pub label: String,
    /// Column label.
    pub sensing: &'static str,
    /// The runs.
    pub runs: Vec<RunResult>,
}

impl Cell {
    /// Completed runs.
    #[must_use]
    pub fn completed(&self) -> usize {
        self.runs.iter().filter(|r| r.completed).count()
    }

    /// Held runs ([`held`]).
    #[must_use]
    pub fn held(&self) -> usize {
        self.runs.iter().filter(|r| r.held).count()
    }

    fn mean(&self, f: impl Fn(&RunResult) -> f64) -> f64 {
        self.runs.iter().map(f).sum::<f64>() / self.runs.len().max(1) as f64
    }

    /// One markdown row: completion, held at the end, mean RMS tread error, mean RMS tread rate,
    /// worst peak |u₁|.
    #[must_use]
    pub fn markdown(&self) -> String {
        let peak = self.runs.iter().map(|r| r.peak_u1).fold(0.0, f64::max);
        format!(
            "| {} | {} | {}/{} | {}/{} | {:.4} | {:.4} | {:.3} |",
            self.label,
            self.sensing,
            self.completed(),
            self.runs.len(),
            self.held(),
            self.runs.len(),
            self.mean(|r| r.rms_tread_error),
            self.mean(|r| r.rms_tread_rate),
            peak
        )
    }

    /// The failed runs, one line each.
    #[must_use]
    pub fn failures(&self) -> Vec<String> {
        self.runs.iter().filter(|r| !r.completed).map(|r| r.end.clone()).collect()
    }
}

/// The preset of a study row (the climb with σ_S = 8, the rest as the paper's robot).
#[must_use]
pub fn preset(kind: Kind) -> Scenario {
    let mut s = Scenario::preset(kind);
    if kind == Kind::Climb {
        s.params.sigma_s = 8.0;
    }
    s
}

fn label(kind: Kind) -> &'static str {
    match kind {
        Kind::Balance => "balance (Table II setup)",
        Kind::Traverse => "traverse alpha* = 100 deg",
        Kind::Climb => "climb, sigma_S = 8, whole tread",
        Kind::Descend => "descend, Table I",
    }
}

fn run_one(s: &Scenario) -> RunResult {
    match simulate(s) {
        Ok(o) => {
            let t2 = o.run.trace.table_two();
            RunResult {
                completed: o.run.end.completed(),
                end: o.run.end.to_string(),
                rms_tread_error: t2.rms_tread_error,
                rms_tread_rate: t2.rms_tread_rate,
                peak_u1: o.run.trace.peak_u()[0],
                held: held(&o),
            }
        }
        Err(e) => RunResult {
            completed: false,
            end: e,
            rms_tread_error: f64::NAN,
            rms_tread_rate: f64::NAN,
            peak_u1: f64::NAN,
            held: false,
        },
    }
}

/// The row label of the descent by the σ_S = 8 robot.
pub const STRONG_DESCENT_LABEL: &str = "descend, sigma_S = 8";

/// The descent by the robot the climb rows fly (σ_S = 8): the Table I robot lacks the sprocket
/// torque to hold the descent's path ([`held`]), so this row shows what the estimators do on a
/// descent that can be held.
#[must_use]
pub fn strong_descent() -> Scenario {
    let mut s = preset(Kind::Descend);
    s.params.sigma_s = preset(Kind::Climb).params.sigma_s;
    s
}

/// The row label of the planned climb.
pub const PLANNED_LABEL: &str = "climb, sigma_S = 8, planned path, 0.178 m step";

/// The planned climb: the σ_S = 8 robot on the path `switchblade plan --param sigma_S=8`
/// writes for the default stair (0.178 m rise, 0.279 m run), with the planner's defaults.
///
/// # Errors
/// The planner's message (never expected for these settings).
pub fn planned_climb() -> Result<Scenario, String> {
    let params = preset(Kind::Climb).params;
    let stair = sb_model::Stair::residential();
    let p = params.build().map_err(|e| e.to_string())?;
    let settings = sb_control::planner::PlanSettings::default();
    let plan = sb_control::planner::plan(&p, &stair, &settings).map_err(|e| e.to_string())?;
    Ok(Scenario::planned_climb(params, &plan, settings))
}

/// The seeds × encoder-errors cell of `kind` with `sensing` (2 · `seeds` runs).
#[must_use]
pub fn seed_cell(kind: Kind, sensing: Sensing, seeds: u64) -> Cell {
    seed_cell_of(&preset(kind), label(kind), sensing, seeds)
}

/// The seeds × encoder-errors cell of any scenario `base` (2 · `seeds` runs).
#[must_use]
pub fn seed_cell_of(base: &Scenario, label: &str, sensing: Sensing, seeds: u64) -> Cell {
    let jobs: Vec<(u64, bool)> = (1..=seeds).flat_map(|seed| [(seed, false), (seed, true)]).collect();
    let runs = jobs
        .par_iter()
        .map(|&(seed, encoder_errors)| {
            let mut s = *base;
            s.seed = seed;
            s.encoder_errors = encoder_errors;
            sensing.apply(&mut s);
            run_one(&s)
        })
        .collect();
    Cell { label: label.to_string(), sensing: sensing.name(), runs }
}

/// The plant of draw `seed`: every parameter of [`DRAWN`] scaled by a factor uniform in
/// [1 − spread, 1 + spread].
#[must_use]
pub fn drawn_plant(base: &Scenario, seed: u64, spread: f64) -> Scenario {
    let mut rng = Rng::seed(seed.wrapping_mul(0x9E37_79B9).wrapping_add(12));
    let mut plant = base.params;
    for name in DRAWN {
        let v = plant.get(name).unwrap_or(f64::NAN);
        let factor = 1.0 + spread * (2.0 * rng.uniform() - 1.0);
        // NAMES holds every drawn name, so set cannot fail.
        let _ = plant.set(name, v * factor);
    }
    Scenario { plant_params: Some(plant), seed, ..*base }
}

/// The robustness cell: `sensing` on `draws` drawn plants of `kind`.
#[must_use]
pub fn robustness_cell(kind: Kind, sensing: Sensing, draws: u64, spread: f64) -> Cell {
    robustness_cell_of(&preset(kind), label(kind), sensing, draws, spread)
}

/// The robustness cell of any scenario `base`.
#[must_use]
pub fn robustness_cell_of(base: &Scenario, label: &str, sensing: Sensing, draws: u64, spread: f64) -> Cell {
    let mut base = *base;
    sensing.apply(&mut base);
    let runs = (1..=draws).into_par_iter().map(|seed| run_one(&drawn_plant(&base, seed, spread))).collect();
    Cell { label: format!("{label}, plant parameters +/-{:.0} %", 100.0 * spread), sensing: sensing.name(), runs }
}

/// The whole table of issue 12 as markdown, with the failures listed under it.
#[must_use]
pub fn estimator_table(seeds: u64, draws: u64, spread: f64) -> String {
    use std::fmt::Write as _;
    let mut cells = Vec::new();
    for kind in [Kind::Balance, Kind::Traverse, Kind::Climb, Kind::Descend] {
        for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Paper), Sensing::Estimator(StateEstimator::Kalman)] {
            cells.push(seed_cell(kind, sensing, seeds));
        }
    }
    for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Paper), Sensing::Estimator(StateEstimator::Kalman)] {
        cells.push(seed_cell_of(&strong_descent(), STRONG_DESCENT_LABEL, sensing, seeds));
    }
    let planned = planned_climb();
    if let Ok(planned) = &planned {
        for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Paper), Sensing::Estimator(StateEstimator::Kalman)] {
            cells.push(seed_cell_of(planned, PLANNED_LABEL, sensing, seeds));
        }
    }
    if draws > 0 {
        for kind in [Kind::Climb, Kind::Descend] {
            for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Kalman)] {
                cells.push(robustness_cell(kind, sensing, draws, spread));
            }
        }
        for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Kalman)] {
            cells.push(robustness_cell_of(&strong_descent(), STRONG_DESCENT_LABEL, sensing, draws, spread));
        }
        if let Ok(planned) = &planned {
            for sensing in [Sensing::Ideal, Sensing::Estimator(StateEstimator::Kalman)] {
                cells.push(robustness_cell_of(planned, PLANNED_LABEL, sensing, draws, spread));
            }
        }
    }
    let mut out = String::new();
    if let Err(e) = &planned {
        let _ = writeln!(out, "(the planned climb's rows are missing: {e})");
    }
    let _ = writeln!(
        out,
        "| scenario | sensing | completed | held at the end | RMS tread error [rad] | RMS tread rate [rad/s] | peak abs(u1) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for c in &cells {
        let _ = writeln!(out, "{}", c.markdown());
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{seeds} IMU seeds x encoder errors off/on per cell; robustness: {draws} plant draws (seed = draw); RMS are means over the runs, peak the worst; held: completed with |alpha - alpha*| <= {HELD_ALPHA} rad and |theta - theta*| <= {HELD_THETA} rad at the last instant."
    );
    for c in &cells {
        let f = c.failures();
        if !f.is_empty() {
            let _ = writeln!(out, "- {} / {}: {} failed, e.g. {}", c.label, c.sensing, f.len(), f[0]);
        }
    }
    out
}
