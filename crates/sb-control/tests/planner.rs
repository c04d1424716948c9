//! The climbing planner: its grid solver against a brute-force search, its optimum against a
//! closed form, its verdicts and its errors.
use sb_control::margin::{Motor, torque_margin};
use sb_control::planner::{Grid, GridPath, PlanError, PlanSettings, plan, solve_grid};
use sb_model::{Params, Stair, StairError};

fn with(name: &str, value: f64) -> Params<f64> {
    let mut b = Params::<f64>::builder();
    b.set(name, value).unwrap();
    b.build().unwrap()
}

/// A small deterministic generator (xorshift) for the random grids.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Every path of a grid: (worst, integral) of the best by worst margin, then integral.
fn brute_force(g: &Grid) -> Option<(f64, f64)> {
    let m = g.rows;
    let mut best: Option<(f64, f64)> = None;
    for (j0, st) in g.start.iter().enumerate() {
        let Some((c, knot, weight)) = *st else { continue };
        // Depth-first over row sequences from column c.
        let mut stack = vec![(c, j0, knot.min(g.margin[c * m + j0]), knot * weight + g.margin[c * m + j0] * g.dw)];
        while let Some((i, j, worst, integral)) = stack.pop() {
            if worst == f64::NEG_INFINITY {
                continue;
            }
            if i == g.cols - 1 {
                let better = match best {
                    None => true,
                    Some((bw, bi)) => worst > bw || (worst == bw && integral > bi),
                };
                if better {
                    best = Some((worst, integral));
                }
                continue;
            }
            for k in j.saturating_sub(g.jump)..=(j + g.jump).min(m - 1) {
                let v = g.margin[(i + 1) * m + k];
                stack.push((i + 1, k, worst.min(v), integral + v * g.dw));
            }
        }
    }
    best
}

/// Worst margin and integral of a solution, recomputed from the grid.
fn evaluate(g: &Grid, p: &GridPath) -> (f64, f64) {
    let (_, knot, weight) = g.start[p.start_row].unwrap();
    let mut worst = knot;
    let mut integral = knot * weight;
    for (k, &j) in p.rows.iter().enumerate() {
        let v = g.margin[(p.first_col + k) * g.rows + j];
        worst = worst.min(v);
        integral += v * g.dw;
    }
    (worst, integral)
}

#[test]
fn grid_solver_matches_brute_force() {
    let mut rng = Lcg(0x5EED);
    let mut solved = 0;
    for case in 0..300 {
        let cols = 2 + case % 5;
        let rows = 2 + (case / 5) % 5;
        let jump = case % 3;
        let margin: Vec<f64> = (0..cols * rows)
            .map(|_| if rng.next() < 0.15 { f64::NEG_INFINITY } else { (rng.next() * 20.0).round() / 10.0 - 0.5 })
            .collect();
        let start: Vec<_> = (0..rows)
            .map(|_| {
                (rng.next() < 0.6).then(|| ((rng.next() * (cols - 1) as f64) as usize, (rng.next() * 20.0).round() / 10.0 - 0.3, 0.01))
            })
            .collect();
        let g = Grid { cols, rows, margin, dw: 0.02, start, jump };
        let dp = solve_grid(&g);
        let bf = brute_force(&g);
        match (&dp, bf) {
            (None, None) => {}
            (Some(p), Some((bw, bi))) => {
                solved += 1;
                let (w, i) = evaluate(&g, p);
                assert_eq!(p.worst, bw, "case {case}: worst margin");
                assert_eq!(w, bw, "case {case}: the path attains the reported worst margin");
                assert!((p.integral - bi).abs() < 1e-12 && (i - bi).abs() < 1e-12, "case {case}: tie-break {i} vs {bi}");
                assert_eq!(p.rows.len(), cols - p.first_col);
                for pair in p.rows.windows(2) {
                    assert!(pair[0].abs_diff(pair[1]) <= jump, "case {case}: slope limit");
                }
            }
            _ => panic!("case {case}: the solver and the brute force disagree on existence: {dp:?} vs {bf:?}"),
        }
    }
    assert!(solved > 100, "too few solvable cases ({solved}) to test anything");
}

#[test]
fn a_line_of_best_margin_is_followed() {
    // margin = 1 − |α_j − α_line(i)|: the optimum follows the line exactly (worst margin 1).
    let (cols, rows) = (12, 30);
    let line = |i: usize| 3 + 2 * i;
    let margin = (0..cols).flat_map(|i| (0..rows).map(move |j| 1.0 - (j as f64 - line(i) as f64).abs() / 10.0)).collect();
    let mut start = vec![None; rows];
    for (j, s) in start.iter_mut().enumerate() {
        *s = Some((0, 1.0 - (j as f64 - 3.0).abs() / 10.0, 0.0));
    }
    let g = Grid { cols, rows, margin, dw: 0.01, start, jump: 2 };
    let p = solve_grid(&g).unwrap();
    assert_eq!(p.worst, 1.0);
    assert_eq!(p.rows, (0..cols).map(line).collect::<Vec<_>>());
    // With a slope limit of one row per column the line cannot be followed: the best worst
    // margin is then known too (the path falls behind by one row per column after the first).
    let g1 = Grid { jump: 1, ..g };
    let p1 = solve_grid(&g1).unwrap();
    let behind = (cols - 1) as f64 / 2.0; // meeting halfway: start above, end below the line
    assert!(p1.worst < 1.0 && p1.worst >= 1.0 - behind.ceil() / 10.0 - 1e-12, "{}", p1.worst);
}

/// The sprocket motor's margin depends on α* only and falls as the tread steepens
/// (α* ∈ (90°, 180°)); when it binds everywhere, the optimum is that margin at the steepest
/// α* the path cannot avoid: the larger of the smallest α* that starts a climb (the far end on
/// the floor with the contact at the end clearance) and the smallest α* reachable at the end
/// of the tread (eq 17 with the |θ*| limit). Both by bisection, independently of the grid.
#[test]
fn optimum_matches_the_closed_form_when_the_sprocket_motor_binds() {
    let p = with("sigma_S", 8.0);
    let st = Stair::residential();
    let s = PlanSettings { alpha_steps: 641, ..PlanSettings::default() }; // 0.125° rows
    let planned = plan(&p, &st, &s).unwrap();
    assert_eq!(planned.binding, Motor::Sprocket);
    let bisect = |f: &dyn Fn(f64) -> bool, mut lo: f64, mut hi: f64| {
        // f(lo) false, f(hi) true.
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if f(mid) { hi = mid } else { lo = mid }
        }
        hi
    };
    let (lo, hi) = (95f64.to_radians(), 175f64.to_radians());
    let a_start = bisect(&|a| st.start_w(&p, a).is_some_and(|w| w >= s.end_clearance), lo, hi);
    let w_end = p.tread_length() - s.end_clearance;
    let limit = s.max_chassis_angle.sin();
    let a_end = bisect(&|a| sb_model::equilibrium::sin_theta_star(&p, w_end, a).abs() <= limit, lo, hi);
    let a_star = a_start.max(a_end);
    let closed_form = torque_margin(&p, w_end, a_star, s.tilt_reserve).unwrap().sprocket.margin();
    let row = (s.alpha_max - s.alpha_min) / (s.alpha_steps - 1) as f64;
    // The grid's optimum is the margin at the first row at or past α*: within one row of it.
    let slope = (torque_margin(&p, w_end, a_star + row, s.tilt_reserve).unwrap().sprocket.margin() - closed_form).abs();
    assert!(planned.worst_margin <= closed_form + 1e-12, "{} > {closed_form}", planned.worst_margin);
    assert!(closed_form - planned.worst_margin <= slope + 1e-12, "{} vs {closed_form} (one row {slope})", planned.worst_margin);
    assert!((planned.worst_at.1 - a_star).abs() <= row + 1e-12);
    // The planned path beats the paper's constant 150°: its worst margin there is lower.
    let paper = torque_margin(&p, 0.1, 150f64.to_radians(), s.tilt_reserve).unwrap().worst();
    assert!(planned.worst_margin > paper + 0.1, "{} vs {paper}", planned.worst_margin);
}

#[test]
fn the_path_honours_geometry_reachability_and_slope() {
    let p = with("sigma_S", 8.0);
    let st = Stair::residential();
    let s = PlanSettings::default();
    let pl = plan(&p, &st, &s).unwrap();
    let (w, a) = (pl.path.w(), pl.path.alpha());
    // Starts with the far end on the floor, ends at the end clearance.
    assert!(st.far_end_clearance(&p, w[0], a[0]).abs() < 1e-9);
    assert!((w[w.len() - 1] - (p.tread_length() - s.end_clearance)).abs() < 1e-12);
    for k in 0..w.len() {
        assert!(st.far_end_clearance(&p, w[k], a[k]) >= -1e-9, "far end under the floor at knot {k}");
        assert!(sb_model::equilibrium::sin_theta_star(&p, w[k], a[k]).abs() <= s.max_chassis_angle.sin() + 1e-12);
        if k > 0 {
            let slope = (a[k] - a[k - 1]) / (w[k] - w[k - 1]);
            assert!(k == 1 || slope.abs() <= s.max_slope + 1e-9, "slope {slope} at knot {k}");
        }
    }
    // The verdict's figures are the path's.
    let worst = w.iter().zip(a).map(|(&w, &a)| torque_margin(&p, w, a, s.tilt_reserve).unwrap().worst()).fold(f64::INFINITY, f64::min);
    assert_eq!(worst, pl.worst_margin);
    assert!((pl.budget.margin() - pl.worst_margin).abs() < 1e-15);
    assert!(pl.mean_margin >= pl.worst_margin);
}

#[test]
fn verdicts_follow_the_motor() {
    let st = Stair::residential();
    let s = PlanSettings::default();
    let table_i = plan(&Params::switchblade(), &st, &s).unwrap();
    let strong = plan(&with("sigma_S", 8.0), &st, &s).unwrap();
    let weak = plan(&with("sigma_S", 3.5), &st, &s).unwrap();
    assert_eq!(table_i.binding, Motor::Sprocket);
    assert!(table_i.worst_margin < 0.01, "Table I is at best marginal: {}", table_i.worst_margin);
    assert!(strong.worst_margin > table_i.worst_margin + 0.3);
    assert!(!weak.feasible() && weak.worst_margin < 0.0);
    // A lower step is easier: the steepest angle it forces is lower.
    let low = plan(&with("sigma_S", 8.0), &Stair { rise: 0.10, run: 0.279 }, &s).unwrap();
    assert!(low.worst_margin >= strong.worst_margin, "{} vs {}", low.worst_margin, strong.worst_margin);
}

#[test]
fn bad_stairs_settings_and_unreachable_plans_are_named() {
    let p = Params::<f64>::switchblade();
    let s = PlanSettings::default();
    let err = |rise: f64, run: f64| plan(&p, &Stair { rise, run }, &s).unwrap_err();
    assert!(matches!(err(0.5, 0.279), PlanError::Stair(StairError::RiseBeyondTread { .. })));
    assert!(err(0.5, 0.279).to_string().contains("more than the tread can span"));
    assert!(matches!(err(0.178, -0.1), PlanError::Stair(StairError::NonPositiveRun { .. })));
    assert!(matches!(err(-0.1, 0.279), PlanError::Stair(StairError::NonPositiveRise { .. })));
    assert!(matches!(err(f64::NAN, 0.279), PlanError::Stair(StairError::NotFinite)));
    // A rise the tread spans only near vertical, beyond the grid's alpha_max: no start.
    let e = err(0.31, 0.279);
    assert!(matches!(e, PlanError::NoStart { .. }), "{e}");
    // A short run puts the far end beyond the step below.
    assert!(matches!(err(0.178, 0.05), PlanError::NoStart { .. }));
    // A chassis-angle limit so tight that the end of the tread is off the manifold.
    let tight = PlanSettings { max_chassis_angle: 20f64.to_radians(), ..s };
    let e = plan(&p, &Stair::residential(), &tight).unwrap_err();
    assert!(matches!(e, PlanError::NoPath { .. } | PlanError::NoStart { .. }), "{e}");
    assert!(e.to_string().contains("unreachable plan") || e.to_string().contains("no climb can start"));
    for bad in [
        PlanSettings { max_slope: 20.0, ..s },
        PlanSettings { alpha_min: 2.0, alpha_max: 1.9, ..s },
        PlanSettings { w_steps: 500, ..s },
        PlanSettings { end_clearance: 0.2, ..s },
        PlanSettings { tilt_reserve: f64::NAN, ..s },
        PlanSettings { end_alpha_min: 176f64.to_radians(), ..s },
        PlanSettings { end_alpha_min: f64::NAN, ..s },
        PlanSettings { start_alpha: Some(f64::NAN), ..s },
        PlanSettings { start_alpha: Some(3.1), ..s },
    ] {
        assert!(matches!(plan(&p, &Stair::residential(), &bad), Err(PlanError::Setting(_))), "{bad:?}");
    }
}

/// The climb's end held to α* ≥ `end_alpha_min` (issue 16: the step onto the top face starts
/// where the robot balances at the run's end). σ_S = 8, the run's end (no clearance): free, the
/// plan ends at 142°; held to 146°, it ends at 146° with the worst margin lower (0.449 → 0.411)
/// and the same start; below the free end the constraint changes nothing; held too steep
/// (174°), the plan's verdict is infeasible (worst margin −0.598, the sprocket motor).
#[test]
fn the_end_can_be_held_steep() {
    let mut b = Params::<f64>::builder();
    b.sigma_s = 8.0;
    let p = b.build().unwrap();
    let free = PlanSettings { end_clearance: 0.0, ..PlanSettings::default() };
    let stair = Stair::residential();
    let a = plan(&p, &stair, &free).unwrap();
    let held = plan(&p, &stair, &PlanSettings { end_alpha_min: 146f64.to_radians(), ..free }).unwrap();
    let below = plan(&p, &stair, &PlanSettings { end_alpha_min: 130f64.to_radians(), ..free }).unwrap();
    let end = |pl: &sb_control::planner::Plan| pl.path.alpha().last().unwrap().to_degrees();
    println!("free: ends at {:.2} deg, worst {:.4}; held to 146: {:.2} deg, worst {:.4}; held to 130: {:.2}", end(&a), a.worst_margin, end(&held), held.worst_margin, end(&below));
    assert!((end(&a) - 142.0).abs() < 1e-9 && (end(&held) - 146.0).abs() < 1e-9);
    assert!(held.worst_margin < a.worst_margin && held.worst_margin > 0.4);
    assert_eq!(a.path.w()[0], held.path.w()[0]);
    // A whole degree whose radians fall an ulp off the grid's row (145°, 154°, ...) keeps it.
    for deg in [145.0f64, 154.0] {
        let at = plan(&p, &stair, &PlanSettings { end_alpha_min: deg.to_radians(), ..free }).unwrap();
        assert!((end(&at) - deg).abs() < 1e-9, "held to {deg}: ends at {}", end(&at));
    }
    assert_eq!(below.path, a.path);
    // Held to 174°, the best path has no margin left (the sprocket motor): the verdict says so.
    let steep = plan(&p, &stair, &PlanSettings { end_alpha_min: 174f64.to_radians(), ..free }).unwrap();
    println!("held to 174: worst {:.4} ({:?})", steep.worst_margin, steep.binding);
    assert!(!steep.feasible() && steep.worst_margin < 0.0);
}

/// The climb's start held to one tread angle (issue 16: the floor → edge transfer hands over
/// at its touch's α, the far end on the floor). σ_S = 8, the run's end at α* ≥ 146°: free, the
/// plan starts at 130° (w* 3.1 mm); held to 162°, it starts on that row at the two-contact
/// pose's w_S(162°) = 0.1208 m and, the slope limit (2 rad/m) allowing no steeper descent,
/// ends at 151° (worst margin 0.467, lower than free); held to a row the grid rounds to (the
/// nearest, within half a row) it is that row; where the far end cannot reach the floor or no
/// balance exists (100°), no start.
#[test]
fn the_start_can_be_held_to_the_touch() {
    let mut b = Params::<f64>::builder();
    b.sigma_s = 8.0;
    b.normal_force = sb_model::params::NormalForce::Static;
    let p = b.build().unwrap();
    let stair = Stair::residential();
    let free = PlanSettings { end_clearance: 0.0, end_alpha_min: 146f64.to_radians(), ..PlanSettings::default() };
    let a = plan(&p, &stair, &free).unwrap();
    let held = plan(&p, &stair, &PlanSettings { start_alpha: Some(162f64.to_radians()), ..free }).unwrap();
    let (w, al) = (held.path.w(), held.path.alpha());
    println!("free: starts at {:.2} deg, w {:.4}; held to 162: starts at {:.2} deg, w {:.4}, ends at {:.2} deg, worst {:.4} (free {:.4})", a.path.alpha()[0].to_degrees(), a.path.w()[0], al[0].to_degrees(), w[0], al.last().unwrap().to_degrees(), held.worst_margin, a.worst_margin);
    assert!((a.path.alpha()[0].to_degrees() - 130.0).abs() < 1e-9);
    assert!((al[0].to_degrees() - 162.0).abs() < 1e-9 && (w[0] - stair.start_w(&p, al[0]).unwrap()).abs() < 1e-15);
    assert!((al.last().unwrap().to_degrees() - 151.0).abs() < 1e-9 && held.worst_margin < a.worst_margin && held.worst_margin > 0.4);
    let near = plan(&p, &stair, &PlanSettings { start_alpha: Some(162.2f64.to_radians()), ..free }).unwrap();
    assert_eq!(near.path, held.path);
    assert!(matches!(plan(&p, &stair, &PlanSettings { start_alpha: Some(100f64.to_radians()), ..free }), Err(PlanError::NoStart { .. })));
}
