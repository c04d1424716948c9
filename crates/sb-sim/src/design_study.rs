//! The design study of issue 14: which change to the Table I robot makes it climb a stair, and
//! by how much. `switchblade study` runs it.
//!
//! **Candidates.** The changes the paper's conclusion names (§V), each as a factor on Table I in
//! the direction it argues for:
//! - a lighter chassis (m_C × 0.9 … 0.25) whose centre of mass sits further from the pivot
//!   (L_C × 1.1 … 2);
//! - the tread assembly's centre of mass nearer the pivot (L_T × 0.9 … 0.25: the model keeps the
//!   pivot at the sprocket end, so "the pivot closer to the centre of the tread assemblies" is L_T,
//!   the distance between them);
//! - a timing belt instead of tread links: less friction and stiction (μ_k and μ_s together,
//!   × 0.9 … 0.25) and less rubbing between chassis and tread assemblies (c_T and c_s together);
//! - a stronger sprocket motor (σ_S × 1.1 … 2).
//!
//! Every single change and every pair of changes to two different parameters. A change's size
//! is |ln factor| (a pair's, the sum), so ×2 and ×0.5 are equally large.
//!
//! **Each candidate** gets its own plan ([`sb_control::planner::plan`], default settings, the
//! stair given) and, if the plan exists, two closed-loop checks on that path with the modelled
//! sensors and the Kalman filter: noise seeds 1..=n (encoder errors on the even ones), and
//! plants drawn ±spread around the candidate ([`crate::study::drawn_plant`]) while the design
//! keeps the candidate's values. A candidate *climbs* when both complete at least 95 %.
//!
//! **Maps.** [`margin_map`]: the planner's worst margin over factor × rise for each parameter
//! (planner only, no simulation).

use std::fmt::Write as _;

use sb_control::planner::{PlanSettings, plan};
use sb_model::{ParamsBuilder, Stair};

use crate::scenario::Scenario;
use crate::study::drawn_plant;

/// The parameters the study changes, with the factors tried (the direction §V argues for).
pub const CHANGES: [(&str, [f64; 4]); 6] = [
    ("m_C", [0.9, 0.75, 0.5, 0.25]),
    ("L_C", [1.1, 1.25, 1.5, 2.0]),
    ("L_T", [0.9, 0.75, 0.5, 0.25]),
    ("mu_k", [0.9, 0.75, 0.5, 0.25]),
    ("c_T", [0.9, 0.75, 0.5, 0.25]),
    ("sigma_S", [1.1, 1.25, 1.5, 2.0]),
];

/// The completion a candidate needs over seeds and over drawn plants to count as climbing.
pub const REQUIRED: f64 = 0.95;

/// The study's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudySettings {
    /// The stair's rise \[m\] (default 0.178).
    pub rise: f64,
    /// The stair's run \[m\] (default 0.279).
    pub run: f64,
    /// Noise seeds per candidate (default 20).
    pub seeds: u64,
    /// Drawn plants per candidate (default 40).
    pub draws: u64,
    /// Relative spread of the drawn plants (default 0.1).
    pub spread: f64,
    /// The treads' Coulomb coefficient on the edge, if the plans must keep α* where they can
    /// perch ([`PlanSettings::with_edge_friction`]; default `None`: the paper's rolling). The
    /// runs still fly the edge model, whose rolling the plan then needs only within that μ at
    /// rest (the floating base checks the rest: `tests/floating_climb.rs`).
    pub edge_friction: Option<f64>,
}

impl Default for StudySettings {
    fn default() -> Self {
        Self { rise: 0.178, run: 0.279, seeds: 20, draws: 40, spread: 0.1, edge_friction: None }
    }
}

impl StudySettings {
    /// The planner settings of the study's plans.
    #[must_use]
    pub fn plan_settings(&self) -> PlanSettings {
        let s = PlanSettings::default();
        self.edge_friction.map_or(s, |mu| s.with_edge_friction(mu))
    }
}

/// What one candidate did.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidateResult {
    /// (parameter, factor) pairs applied to Table I (empty: Table I itself).
    pub changes: Vec<(&'static str, f64)>,
    /// Σ |ln factor|.
    pub size: f64,
    /// The planner's worst margin, or why there is no plan.
    pub margin: Result<f64, String>,
    /// The binding motor at the worst point ("" without a plan).
    pub binding: &'static str,
    /// Completed runs over the seeds, and how many ran.
    pub seeds: (usize, usize),
    /// Completed runs over the drawn plants, and how many ran.
    pub draws: (usize, usize),
}

impl CandidateResult {
    /// Whether both closed-loop checks reach [`REQUIRED`] (and a plan exists).
    #[must_use]
    pub fn climbs(&self) -> bool {
        let rate = |(done, n): (usize, usize)| n > 0 && done as f64 >= REQUIRED * n as f64;
        self.margin.is_ok() && rate(self.seeds) && rate(self.draws)
    }

    /// "m_C x0.5, L_C x1.5" (or "Table I").
    #[must_use]
    pub fn label(&self) -> String {
        if self.changes.is_empty() {
            return "Table I".into();
        }
        self.changes.iter().map(|(n, f)| format!("{n} x{f}")).collect::<Vec<_>>().join(", ")
    }
}

/// Table I with `changes` applied (μ_s follows μ_k, c_s follows c_T: a timing belt lowers both).
///
/// # Errors
/// An unknown parameter name.
pub fn robot(changes: &[(&'static str, f64)]) -> Result<ParamsBuilder, String> {
    let mut b = ParamsBuilder::default();
    for &(name, factor) in changes {
        let companions: &[&str] = match name {
            "mu_k" => &["mu_k", "mu_s"],
            "c_T" => &["c_T", "c_s"],
            _ => core::slice::from_ref(&name),
        };
        for &n in companions {
            let v = b.get(n).ok_or_else(|| format!("unknown parameter {n}"))?;
            b.set(n, v * factor).map_err(|e| format!("{n}: {e}"))?;
        }
    }
    Ok(b)
}

/// Every candidate: Table I, each single change, each pair of changes to two parameters.
#[must_use]
pub fn candidates() -> Vec<Vec<(&'static str, f64)>> {
    let mut out = vec![Vec::new()];
    for (name, factors) in CHANGES {
        for f in factors {
            out.push(vec![(name, f)]);
        }
    }
    for (i, (a, fa)) in CHANGES.iter().enumerate() {
        for (b, fb) in &CHANGES[i + 1..] {
            for x in fa {
                for y in fb {
                    out.push(vec![(*a, *x), (*b, *y)]);
                }
            }
        }
    }
    out
}

/// The noise-seed runs that verify a climb in closed loop (`switchblade plan --verify N` and
/// the study): `base` with seeds 1..=n, encoder errors on for the even seeds.
#[must_use]
pub fn verification_runs(base: &Scenario, n: u64) -> Vec<Scenario> {
    (1..=n).map(|seed| Scenario { seed, encoder_errors: seed % 2 == 0, ..*base }).collect()
}

/// Runs the study over `candidates` on `threads` threads (all cores if `None`).
///
/// # Errors
/// A bad stair or settings, or a thread pool that cannot start.
pub fn run(candidates: &[Vec<(&'static str, f64)>], s: &StudySettings, threads: Option<usize>) -> Result<Vec<CandidateResult>, String> {
    let probe = sb_model::Params::<f64>::switchblade();
    let stair = Stair::new(&probe, s.rise, s.run).map_err(|e| format!("impossible stair: {e}"))?;
    if !(s.spread.is_finite() && (0.0..1.0).contains(&s.spread)) {
        return Err(format!("spread must be a fraction in [0, 1), got {}", s.spread));
    }
    let mut results = Vec::with_capacity(candidates.len());
    let mut scenarios = Vec::new();
    let mut owner = Vec::new();
    for (k, changes) in candidates.iter().enumerate() {
        let size = changes.iter().map(|(_, f)| f.ln().abs()).sum();
        let mut result = CandidateResult { changes: changes.clone(), size, margin: Err(String::new()), binding: "", seeds: (0, 0), draws: (0, 0) };
        let planned = robot(changes).and_then(|b| {
            let p = b.build::<f64>().map_err(|e| e.to_string())?;
            plan(&p, &stair, &s.plan_settings()).map(|pl| (b, pl)).map_err(|e| e.to_string())
        });
        match planned {
            Err(e) => result.margin = Err(e),
            Ok((b, pl)) => {
                result.margin = Ok(pl.worst_margin);
                result.binding = pl.binding.name();
                // A drawn robot flies the plan made for it as the perch calibration measures it.
                let base = Scenario::planned_climb(b, &pl, s.plan_settings());
                for run in verification_runs(&base, s.seeds) {
                    scenarios.push(run);
                    owner.push((k, false));
                }
                for seed in 1..=s.draws {
                    scenarios.push(drawn_plant(&base, seed, s.spread));
                    owner.push((k, true));
                }
            }
        }
        results.push(result);
    }
    let summaries = crate::sweep::run(&scenarios, threads)?;
    for ((k, drawn), summary) in owner.into_iter().zip(summaries) {
        let done = usize::from(summary.is_ok_and(|r| r.completed));
        let cell = if drawn { &mut results[k].draws } else { &mut results[k].seeds };
        cell.0 += done;
        cell.1 += 1;
    }
    Ok(results)
}

/// The study's report (markdown): the verdict for Table I, the smallest single change and pair
/// that climb, and the table of every single change.
#[must_use]
pub fn report(results: &[CandidateResult], s: &StudySettings) -> String {
    let mut out = String::new();
    let margin = |r: &CandidateResult| match &r.margin {
        Ok(m) => format!("{m:.3}"),
        Err(e) => format!("no plan ({e})"),
    };
    let rate = |(done, n): (usize, usize)| if n == 0 { "-".to_string() } else { format!("{done}/{n}") };
    let _ = writeln!(
        out,
        "Design study: a {} m rise, {} m run; each candidate on its own plan, {} noise seeds and {} plants drawn +/-{:.0} % (Kalman filter, modelled sensors); climbs = both >= {:.0} %.\n",
        s.rise,
        s.run,
        s.seeds,
        s.draws,
        100.0 * s.spread,
        100.0 * REQUIRED
    );
    let smallest = |n: usize| {
        results.iter().filter(|r| r.changes.len() == n && r.climbs()).min_by(|a, b| a.size.total_cmp(&b.size))
    };
    if let Some(t) = results.iter().find(|r| r.changes.is_empty()) {
        let _ = writeln!(out, "- Table I: margin {}, seeds {}, drawn plants {}{}", margin(t), rate(t.seeds), rate(t.draws), if t.climbs() { " (climbs)" } else { "" });
    }
    for (n, what) in [(1, "single change"), (2, "pair of changes")] {
        match smallest(n) {
            Some(r) => {
                let _ = writeln!(out, "- smallest {what} that climbs: {} (size {:.2}; margin {}, seeds {}, drawn plants {})", r.label(), r.size, margin(r), rate(r.seeds), rate(r.draws));
            }
            None => {
                let _ = writeln!(out, "- no {what} of the study climbs");
            }
        }
    }
    let _ = writeln!(out, "\n| change | size | worst margin | binding | seeds | drawn plants | climbs |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for r in results.iter().filter(|r| r.changes.len() <= 1) {
        let _ = writeln!(
            out,
            "| {} | {:.2} | {} | {} | {} | {} | {} |",
            r.label(),
            r.size,
            margin(r),
            r.binding,
            rate(r.seeds),
            rate(r.draws),
            if r.climbs() { "yes" } else { "no" }
        );
    }
    let climbing_pairs: Vec<_> = results.iter().filter(|r| r.changes.len() == 2 && r.climbs()).collect();
    let _ = writeln!(out, "\n{} of {} pairs climb.", climbing_pairs.len(), results.iter().filter(|r| r.changes.len() == 2).count());
    out
}

/// The candidates as CSV (one row each).
#[must_use]
pub fn csv(results: &[CandidateResult]) -> String {
    let mut out = String::from("change,size,margin,binding,seeds_completed,seeds,draws_completed,draws,climbs\n");
    for r in results {
        let m = r.margin.as_ref().map_or_else(|_| "nan".to_string(), |m| format!("{m}"));
        let _ = writeln!(out, "\"{}\",{},{},{},{},{},{},{},{}", r.label(), r.size, m, r.binding, r.seeds.0, r.seeds.1, r.draws.0, r.draws.1, r.climbs());
    }
    out
}

/// The planner's worst margin for each parameter of [`CHANGES`] at each factor × rise
/// (NaN where there is no plan): rows (parameter, factor, rise, margin).
#[must_use]
pub fn margin_map(factors: &[f64], rises: &[f64], run: f64) -> Vec<(&'static str, f64, f64, f64)> {
    let mut out = Vec::new();
    for (name, _) in CHANGES {
        for &f in factors {
            let Ok(b) = robot(&[(name, f)]) else { continue };
            let Ok(p) = b.build::<f64>() else { continue };
            for &rise in rises {
                let m = plan(&p, &Stair { rise, run }, &PlanSettings::default()).map_or(f64::NAN, |pl| pl.worst_margin);
                out.push((name, f, rise, m));
            }
        }
    }
    out
}
