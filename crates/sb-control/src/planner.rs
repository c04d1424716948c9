//! The climbing planner on the equilibrium manifold (issue 14; feature `alloc`).
//!
//! **Problem.** Choose a path (w*, α*(w*)) from the start of a climb to its end ([`sb_model::stair`]
//! defines both from the stair) that maximizes the worst [`torque_margin`] along it, subject to
//! the geometry (the far end on the floor at the start and above it after, the sprocket end in
//! front of the next riser), the manifold's reachable set (eq 17) with a chassis-angle limit
//! |θ*| ≤ θ_max (a reserve of centre-of-mass shift), and a slope limit |dα*/dw*| ≤ k_max (which
//! also keeps φ* monotone, as the gain table needs: k_max (r + ρ) < 1).
//!
//! **Method: dynamic programming on a grid**, not a convex program. The margin is not concave in
//! (w*, α*) and the reachable set of eq (17) is not convex in general, so a convex formulation
//! would need a relaxation whose optimum is not the path's; on a grid the max–min (bottleneck)
//! problem is solved exactly by one backward sweep, V(i, j) = min(M(i, j), max_k V(i + 1, k)),
//! over columns w_i and rows α_j, k within the slope limit. Among the paths that attain the best
//! worst margin V*, a second sweep keeps the one with the largest ∫ margin dw* (a lexicographic
//! tie-break: the optimum is not unique, since the worst point fixes only part of the path).
//! Cost: O(n_w n_α k) with k the rows a slope step spans; the default 45 × 161 grid plans in
//! milliseconds.
//!
//! A start is a row j: the knot (w_S(α_j), α_j) with the far end on the floor, then the grid from
//! the first column at or past w_S at the same α_j. The path's worst margin counts that knot.
//! Margins are evaluated at the knots; between them α* is linear, and the grid is fine enough
//! (0.5° by default) that the margin moves by less than 0.01 from knot to knot.

use alloc::vec;
use alloc::vec::Vec;
use core::fmt;

use crate::margin::{Motor, MotorBudget, TorqueMargin, torque_margin};
use crate::path::{MAX_KNOTS, Path, PathError};
use sb_model::equilibrium::sin_theta_star;
use sb_model::{Params, Stair, StairError};

/// The planner's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanSettings {
    /// Smallest α* of the grid \[rad\] (default 95°).
    pub alpha_min: f64,
    /// Largest α* of the grid \[rad\] (default 175°: α reaching π is a fall).
    pub alpha_max: f64,
    /// Rows of the grid in α* (default 161: 0.5° steps).
    pub alpha_steps: usize,
    /// Columns of the grid in w* (default 45; at most [`MAX_KNOTS`] − 1).
    pub w_steps: usize,
    /// Tread kept free at each end of the run \[m\] (default 0.02): the climb ends at
    /// w* = tread length − this, and no start may put the contact nearer the sprocket end.
    pub end_clearance: f64,
    /// Largest |dα*/dw*| \[rad/m\] (default 2.0; must be below 1/(r + ρ)).
    pub max_slope: f64,
    /// The regulation reserve's tilt ε \[rad\] ([`torque_margin`]; default 0.05).
    pub tilt_reserve: f64,
    /// Largest |θ*| \[rad\] (default 80°): the chassis keeps some centre-of-mass shift in
    /// reserve, since at |θ*| = 90° eq (17) has no solution for a slightly different robot.
    pub max_chassis_angle: f64,
    /// Smallest α* at the climb's end \[rad\] (default 0: any). A climb that goes on over the
    /// idler's arc onto the step's top face (issue 16) must end where the robot still balances
    /// with the edge at the run's end: for Table I no balance exists there below α = 141.35°
    /// (eq 17's arcsine argument reaches 1), and the arc's step starts from 146°
    /// (`crates/sb-sim/tests/arc_perch.rs`).
    pub end_alpha_min: f64,
    /// The climb's start tread angle \[rad\] (default `None`: any row). `Some(α)` keeps only
    /// the grid's row nearest α (within half a row) as a start: the whole staircase (issue 16)
    /// hands the climb over from the floor → edge transfer at its touch's α (164°), where the
    /// far end rests on the floor at w_S(α).
    pub start_alpha: Option<f64>,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            alpha_min: 95f64.to_radians(),
            alpha_max: 175f64.to_radians(),
            alpha_steps: 161,
            w_steps: 45,
            end_clearance: 0.02,
            max_slope: 2.0,
            tilt_reserve: 0.05,
            max_chassis_angle: 80f64.to_radians(),
            end_alpha_min: 0.0,
            start_alpha: None,
        }
    }
}

impl PlanSettings {
    /// These settings with the α* range narrowed to where the treads can perch on the edge with
    /// Coulomb coefficient `mu` \[-\]: at rest the contact force carries the weight, vertically,
    /// against a run whose normal leans |α − 90°| from vertical, so perching needs
    /// |cot α*| ≤ μ, i.e. |α* − 90°| ≤ atan μ. The edge model's rolling (eq 9) assumes it; the
    /// floating base (sb-sim, issue 16) shows a path outside it sliding off the edge. A
    /// non-positive or NaN `mu` leaves an empty range (no plan).
    ///
    /// ```
    /// use sb_control::planner::PlanSettings;
    /// let s = PlanSettings::default().with_edge_friction(0.8);
    /// assert!((s.alpha_max.to_degrees() - 128.66).abs() < 0.01); // 90° + atan 0.8
    /// assert_eq!(s.alpha_min, PlanSettings::default().alpha_min); // 95° is inside 51.3°
    /// ```
    #[must_use]
    pub fn with_edge_friction(mut self, mu: f64) -> Self {
        let reach = if mu > 0.0 { mu.atan() } else { f64::NEG_INFINITY };
        let half_pi = core::f64::consts::FRAC_PI_2;
        self.alpha_min = self.alpha_min.max(half_pi - reach);
        self.alpha_max = self.alpha_max.min(half_pi + reach);
        self
    }
}

/// Why no plan was made.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The stair cannot be climbed by any path ([`StairError`]).
    Stair(StairError),
    /// A setting is out of range.
    Setting(&'static str),
    /// No tread angle of the grid starts a climb: the far end cannot rest on the lower floor
    /// with the contact on the tread, on the manifold.
    NoStart {
        /// What rules the starts out.
        reason: &'static str,
    },
    /// Starts exist but no path reaches the end of the tread within the constraints.
    NoPath {
        /// w* \[m\] beyond which no path continues.
        stuck_at: f64,
    },
    /// The path found could not be built (never expected: the planner checks what `Path` does).
    Path(PathError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Stair(e) => write!(f, "{e}"),
            Self::Setting(s) => write!(f, "invalid planner setting: {s}"),
            Self::NoStart { reason } => write!(f, "no climb can start: {reason}"),
            Self::NoPath { stuck_at } => write!(
                f,
                "unreachable plan: no path on the equilibrium manifold (eq 17, |theta*| limit, slope limit) continues past w* = {stuck_at:.4} m to the end of the tread"
            ),
            Self::Path(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for PlanError {}

/// A planned climb and its verdict.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// The stair it climbs.
    pub stair: Stair<f64>,
    /// The path, from the start (far end on the floor) to the end of the tread.
    pub path: Path<f64>,
    /// The worst torque margin along the path (the objective).
    pub worst_margin: f64,
    /// (w*, α*) of the worst point \[m, rad\].
    pub worst_at: (f64, f64),
    /// The binding constraint: the motor whose margin is the worst there.
    pub binding: Motor,
    /// That motor's budget at the worst point.
    pub budget: MotorBudget<f64>,
    /// Mean margin over the path (in w*).
    pub mean_margin: f64,
}

impl Plan {
    /// Whether every point of the path keeps a positive margin.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.worst_margin > 0.0
    }
}

/// A planning problem on a grid, independent of the robot: what [`solve_grid`] solves (and what
/// the tests compare with a brute-force search).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Columns (w*).
    pub cols: usize,
    /// Rows (α*).
    pub rows: usize,
    /// Node margins, row-major by column: `margin[i * rows + j]`; −∞ where infeasible.
    pub margin: Vec<f64>,
    /// Column widths for the tie-break integral: the w* step.
    pub dw: f64,
    /// Per row: `Some((first column, start-knot margin, start-knot weight))` if the row starts a
    /// path. The weight is the w* distance from the knot to the first column.
    pub start: Vec<Option<(usize, f64, f64)>>,
    /// Rows a step from one column to the next may move, up or down.
    pub jump: usize,
}

/// The solution of a [`Grid`]: the start row, its first column, the row at every column from
/// there on, the worst margin and the tie-break integral.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// The start row.
    pub start_row: usize,
    /// The first column of the path.
    pub first_col: usize,
    /// Rows at columns `first_col..cols`.
    pub rows: Vec<usize>,
    /// The worst margin (start knot included).
    pub worst: f64,
    /// Σ margin · width over the path (start knot included).
    pub integral: f64,
}

/// Solves a grid problem exactly: the bottleneck sweep, then the tie-break sweep among the paths
/// that attain the best worst margin. `None` if no start connects to the last column.
#[must_use]
pub fn solve_grid(g: &Grid) -> Option<GridPath> {
    let (n, m) = (g.cols, g.rows);
    if n == 0 || m == 0 {
        return None;
    }
    let at = |i: usize, j: usize| g.margin[i * m + j];
    let window = |j: usize| j.saturating_sub(g.jump)..=(j + g.jump).min(m - 1);
    // Bottleneck: v[i][j] = best worst margin from node (i, j) to the last column.
    let mut v = vec![f64::NEG_INFINITY; n * m];
    for j in 0..m {
        v[(n - 1) * m + j] = at(n - 1, j);
    }
    for i in (0..n - 1).rev() {
        for j in 0..m {
            let next = window(j).map(|k| v[(i + 1) * m + k]).fold(f64::NEG_INFINITY, f64::max);
            v[i * m + j] = at(i, j).min(next);
        }
    }
    let start_value = |j: usize| g.start[j].map(|(c, knot, _)| knot.min(v[c * m + j]));
    let best = (0..m).filter_map(start_value).fold(f64::NEG_INFINITY, f64::max);
    if best == f64::NEG_INFINITY {
        return None;
    }
    // Tie-break among nodes that keep the best worst margin: the largest Σ margin · dw.
    let keeps = |x: f64| x >= best;
    let mut s = vec![f64::NEG_INFINITY; n * m];
    let mut choice = vec![usize::MAX; n * m];
    for j in 0..m {
        if keeps(at(n - 1, j)) {
            s[(n - 1) * m + j] = at(n - 1, j) * g.dw;
        }
    }
    for i in (0..n - 1).rev() {
        for j in 0..m {
            if !keeps(at(i, j)) {
                continue;
            }
            let mut best_k = None;
            for k in window(j) {
                let sk = s[(i + 1) * m + k];
                if sk > f64::NEG_INFINITY && best_k.is_none_or(|(_, b)| sk > b) {
                    best_k = Some((k, sk));
                }
            }
            if let Some((k, sk)) = best_k {
                s[i * m + j] = at(i, j) * g.dw + sk;
                choice[i * m + j] = k;
            }
        }
    }
    let mut pick: Option<(usize, f64)> = None;
    for j in 0..m {
        if let Some((c, knot, weight)) = g.start[j] {
            let sc = s[c * m + j];
            if keeps(knot) && sc > f64::NEG_INFINITY {
                let total = knot * weight + sc;
                if pick.is_none_or(|(_, b)| total > b) {
                    pick = Some((j, total));
                }
            }
        }
    }
    let (start_row, integral) = pick?;
    let first_col = g.start[start_row]?.0;
    let mut rows = vec![start_row];
    let mut j = start_row;
    for i in first_col..n - 1 {
        j = choice[i * m + j];
        rows.push(j);
    }
    Some(GridPath { start_row, first_col, rows, worst: best, integral })
}

/// Plans the climb of `stair` for the robot `p`.
///
/// # Errors
/// [`PlanError`]: an impossible stair, bad settings, no start, or no path to the end.
///
/// # Example
/// The default step (0.178 m rise) with σ_S doubled: the planner finds a path with a positive
/// margin, limited by the sprocket motor; the Table I robot is left with almost none (§IV-D:
/// "not practically feasible").
/// ```
/// use sb_control::planner::{PlanSettings, plan};
/// use sb_model::{Params, Stair};
/// let settings = PlanSettings::default();
/// let mut b = Params::<f64>::builder();
/// b.set("sigma_S", 8.0).unwrap();
/// let strong = b.build().unwrap();
/// let ok = plan(&strong, &Stair::residential(), &settings).unwrap();
/// assert!(ok.feasible() && ok.worst_margin > 0.3);
/// let table_i = plan(&Params::switchblade(), &Stair::residential(), &settings).unwrap();
/// assert!(table_i.worst_margin < 0.01);
/// ```
pub fn plan(p: &Params<f64>, stair: &Stair<f64>, settings: &PlanSettings) -> Result<Plan, PlanError> {
    let stair = Stair::new(p, stair.rise, stair.run).map_err(PlanError::Stair)?;
    let s = settings;
    let finite = [s.alpha_min, s.alpha_max, s.end_clearance, s.max_slope, s.tilt_reserve, s.max_chassis_angle, s.end_alpha_min];
    if finite.iter().any(|v| !v.is_finite()) {
        return Err(PlanError::Setting("every setting must be finite"));
    }
    let pi = core::f64::consts::PI;
    if !(0.0 < s.alpha_min && s.alpha_min < s.alpha_max && s.alpha_max < pi) {
        return Err(PlanError::Setting("need 0 < alpha_min < alpha_max < pi"));
    }
    if s.alpha_steps < 2 || s.w_steps < 2 || s.w_steps >= MAX_KNOTS {
        return Err(PlanError::Setting("need alpha_steps >= 2 and 2 <= w_steps < MAX_KNOTS"));
    }
    let len = p.tread_length();
    if !(s.end_clearance >= 0.0 && 2.0 * s.end_clearance < len) {
        return Err(PlanError::Setting("end_clearance must be in [0, tread_length / 2)"));
    }
    if !(s.max_slope > 0.0 && s.max_slope * p.r_rho() < 1.0) {
        return Err(PlanError::Setting("max_slope must be in (0, 1/(r + rho)) so that phi* stays monotone"));
    }
    if !(s.max_chassis_angle > 0.0 && s.max_chassis_angle <= core::f64::consts::FRAC_PI_2) {
        return Err(PlanError::Setting("max_chassis_angle must be in (0, pi/2]"));
    }
    if s.tilt_reserve < 0.0 {
        return Err(PlanError::Setting("tilt_reserve must be non-negative"));
    }
    if s.end_alpha_min > s.alpha_max {
        return Err(PlanError::Setting("end_alpha_min must not exceed alpha_max"));
    }
    let (n, m) = (s.w_steps, s.alpha_steps);
    let row_step = (s.alpha_max - s.alpha_min) / (m - 1) as f64;
    // The one start row when the start's α is given: the nearest, within half a row.
    let start_row = match s.start_alpha {
        None => None,
        Some(a) if a.is_finite() && (s.alpha_min - 0.5 * row_step..=s.alpha_max + 0.5 * row_step).contains(&a) => {
            Some((((a - s.alpha_min) / row_step).round() as usize).min(m - 1))
        }
        Some(_) => return Err(PlanError::Setting("start_alpha must be finite and within [alpha_min, alpha_max]")),
    };
    let (w_lo, w_hi) = (s.end_clearance, len - s.end_clearance);
    let w_at = |i: usize| w_lo + (w_hi - w_lo) * i as f64 / (n - 1) as f64;
    let a_at = |j: usize| s.alpha_min + (s.alpha_max - s.alpha_min) * j as f64 / (m - 1) as f64;
    let sin_limit = <f64 as nalgebra::ComplexField>::sin(s.max_chassis_angle);
    // The margin at a point, or None where a constraint fails.
    let node = |w: f64, a: f64| -> Option<TorqueMargin<f64>> {
        if sin_theta_star(p, w, a).abs() > sin_limit
            || stair.far_end_clearance(p, w, a) < -1e-12
            || stair.upper_end_clearance(p, w, a) < 0.0
        {
            return None;
        }
        torque_margin(p, w, a, s.tilt_reserve).ok()
    };
    let worst = |t: Option<TorqueMargin<f64>>| t.map_or(f64::NEG_INFINITY, |t| t.worst());
    let mut margin = vec![f64::NEG_INFINITY; n * m];
    for i in 0..n {
        for j in 0..m {
            // The last column only where the climb may end (end_alpha_min; a row within 1e-9
            // rad of it counts, so that a whole degree taken through to_radians, or back from
            // a plan file's degrees, keeps its row).
            if i + 1 < n || a_at(j) >= s.end_alpha_min - 1e-9 {
                margin[i * m + j] = worst(node(w_at(i), a_at(j)));
            }
        }
    }
    let dw = (w_hi - w_lo) / (n - 1) as f64;
    let mut any_geometric_start = false;
    let start: Vec<_> = (0..m)
        .map(|j| {
            if start_row.is_some_and(|r| r != j) {
                return None;
            }
            let a = a_at(j);
            let ws = stair.start_w(p, a)?;
            if !(w_lo - 1e-12..=w_hi).contains(&ws) || stair.far_end_within_run(p, ws, a) < 0.0 {
                return None;
            }
            any_geometric_start = true;
            let c = (0..n).find(|&i| w_at(i) >= ws - 1e-12)?;
            let knot = worst(node(ws.max(w_lo), a));
            (knot > f64::NEG_INFINITY).then_some((c, knot, w_at(c) - ws))
        })
        .collect();
    if start.iter().all(Option::is_none) {
        return Err(PlanError::NoStart {
            reason: if any_geometric_start {
                "where the far end rests on the floor, the equilibrium (eq 17, with the |theta*| limit) does not exist"
            } else {
                "at no tread angle of the grid does the far end rest on the lower floor, within its run, with the contact on the tread"
            },
        });
    }
    let jump = ((s.max_slope * dw) / row_step + 1e-9) as usize; // floor: the ratio is positive
    let grid = Grid { cols: n, rows: m, margin, dw, start, jump };
    let Some(found) = solve_grid(&grid) else {
        // The furthest column any start reaches, for the message.
        let mut reach = vec![false; n * m];
        for (j, st) in grid.start.iter().enumerate() {
            if let Some((c, _, _)) = st
                && grid.margin[c * m + j] > f64::NEG_INFINITY
            {
                reach[c * m + j] = true;
            }
        }
        let mut stuck = 0;
        for i in 0..n - 1 {
            for j in 0..m {
                if reach[i * m + j] {
                    stuck = stuck.max(i);
                    for k in j.saturating_sub(jump)..=(j + jump).min(m - 1) {
                        if grid.margin[(i + 1) * m + k] > f64::NEG_INFINITY {
                            reach[(i + 1) * m + k] = true;
                        }
                    }
                }
            }
        }
        return Err(PlanError::NoPath { stuck_at: w_at(stuck) });
    };
    let c = found.first_col;
    let a0 = a_at(found.start_row);
    let ws = stair.start_w(p, a0).unwrap_or(w_lo).max(w_lo);
    let mut knots: Vec<(f64, f64)> = Vec::with_capacity(n + 1);
    if w_at(c) - ws > 1e-9 {
        knots.push((ws, a0));
    }
    for (k, &j) in found.rows.iter().enumerate() {
        knots.push((w_at(c + k), a_at(j)));
    }
    let path = Path::new(p, &knots, 1).map_err(PlanError::Path)?;
    // The worst knot, its binding motor, and the mean margin (trapezoid in w*).
    let margins: Vec<TorqueMargin<f64>> =
        knots.iter().map(|&(w, a)| node(w, a).ok_or(PlanError::Setting("knot"))).collect::<Result<_, _>>()?;
    let (iw, tw) = margins
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.worst().total_cmp(&b.1.worst()))
        .map(|(i, t)| (i, *t))
        .ok_or(PlanError::Setting("empty path"))?;
    let mut area = 0.0;
    for k in 1..knots.len() {
        area += 0.5 * (margins[k - 1].worst() + margins[k].worst()) * (knots[k].0 - knots[k - 1].0);
    }
    let span = knots[knots.len() - 1].0 - knots[0].0;
    Ok(Plan {
        stair,
        path,
        worst_margin: tw.worst(),
        worst_at: knots[iw],
        binding: tw.binding(),
        budget: tw.of(tw.binding()),
        mean_margin: if span > 0.0 { area / span } else { tw.worst() },
    })
}
