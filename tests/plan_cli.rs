//! `switchblade plan`: the verdict, the plan file, `climb --plan` flying it with the modelled
//! sensors, and the errors for impossible stairs, unreachable plans and bad plan files.

mod common;
use common::cli;

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sb-plan-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn plan_writes_a_path_that_climb_flies_with_the_modelled_sensors() {
    let file = temp("plan.toml");
    let f = file.to_str().unwrap();
    let (code, out, err) = cli(&["plan", "--param", "sigma_S=8", "--out", f]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("verdict             feasible") && out.contains("sprocket motor"), "{out}");
    let text = std::fs::read_to_string(&file).unwrap();
    let plan: toml::Table = toml::from_str(&text).unwrap();
    assert_eq!(plan["stair"]["rise"].as_float(), Some(0.178));
    assert_eq!(plan["params"]["sigma_S"].as_float(), Some(8.0));
    let w = plan["path"]["w"].as_array().unwrap();
    assert_eq!(w.len(), plan["path"]["alpha_deg"].as_array().unwrap().len());
    assert!(plan["verdict"]["worst_margin"].as_float().unwrap() > 0.3);
    // climb --plan takes the robot from the file (sigma_S = 8) and completes.
    let (code, out, err) = cli(&["climb", "--plan", f, "--quiet"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("result              completed"), "{out}");
    // The Table I robot with this plan: the same path, designed for the weaker motor.
    let (code, _, err) = cli(&["descend", "--plan", f, "--quiet", "--duration", "1", "--move-time", "1"]);
    assert!(code == 0 || code == 1, "{err}");
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn plan_names_what_makes_a_stair_impossible_or_a_plan_unreachable() {
    let (code, _, err) = cli(&["plan", "--rise", "0.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("impossible stair") && err.contains("more than the tread can span"), "{err}");
    let (code, _, err) = cli(&["plan", "--run", "-0.2"]);
    assert_eq!(code, 2);
    assert!(err.contains("the run must be positive"), "{err}");
    let (code, out, _) = cli(&["plan", "--rise", "0.31"]);
    assert_eq!(code, 1);
    assert!(out.contains("infeasible: no climb can start"), "{out}");
    let (code, out, _) = cli(&["plan", "--max-chassis-angle", "20"]);
    assert_eq!(code, 1);
    assert!(out.contains("infeasible"), "{out}");
    let (code, out, _) = cli(&["plan", "--param", "sigma_S=3.5"]);
    assert_eq!(code, 1, "a margin below zero is infeasible");
    assert!(out.contains("verdict             infeasible, worst margin -"), "{out}");
    let (code, _, err) = cli(&["plan", "--max-slope", "40"]);
    assert_eq!(code, 2);
    assert!(err.contains("max_slope"), "{err}");
}

/// The plan file keeps the planner settings it was made with, so a flown plan can be made again
/// for a robot measured to differ from its model; a file without them reads as before.
#[test]
fn plan_files_keep_their_planner_settings() {
    let file = temp("settings.toml");
    let f = file.to_str().unwrap();
    let (code, out, err) = cli(&["plan", "--param", "sigma_S=8", "--tilt-reserve", "0.06", "--max-chassis-angle", "78", "--out", f]);
    assert_eq!(code, 0, "{out}{err}");
    let text = std::fs::read_to_string(&file).unwrap();
    let read = switchblade::sim::plan_file::parse(&text, sb_model::ParamsBuilder::default()).unwrap();
    let settings = read.settings.expect("[planner] written");
    assert_eq!(settings.tilt_reserve, 0.06);
    assert!((settings.max_chassis_angle.to_degrees() - 78.0).abs() < 1e-12);
    let defaults = sb_control::planner::PlanSettings::default();
    assert_eq!((settings.alpha_steps, settings.w_steps, settings.max_slope), (defaults.alpha_steps, defaults.w_steps, defaults.max_slope));
    // Without the table (a file from before): the same plan, no settings, flown as given.
    let table: toml::Table = toml::from_str(&text).unwrap();
    let mut old = table.clone();
    old.remove("planner");
    let old = switchblade::sim::plan_file::parse(&toml::to_string(&old).unwrap(), sb_model::ParamsBuilder::default()).unwrap();
    assert_eq!((old.settings, old.knots, old.stair), (None, read.knots, read.stair));
    // A [planner] table from before the end constraint: no constraint.
    assert_eq!(settings.end_alpha_min, 0.0);
    let mut older = table.clone();
    older.get_mut("planner").and_then(toml::Value::as_table_mut).unwrap().remove("end_alpha_min_deg").expect("written");
    let older = switchblade::sim::plan_file::parse(&toml::to_string(&older).unwrap(), sb_model::ParamsBuilder::default()).unwrap();
    assert_eq!(older.settings, Some(settings));
    std::fs::remove_file(&file).unwrap();
    // Held steep at its end (the staircase's step onto the top face): written and read back.
    // 145°: its radians fall an ulp below the grid's row, and again after the file's degrees.
    let (code, out, err) = cli(&["plan", "--param", "sigma_S=8", "--end-clearance", "0", "--end-alpha-min", "145", "--out", f]);
    assert_eq!(code, 0, "{out}{err}");
    let steep = switchblade::sim::plan_file::parse(&std::fs::read_to_string(&file).unwrap(), sb_model::ParamsBuilder::default()).unwrap();
    assert!((steep.settings.unwrap().end_alpha_min.to_degrees() - 145.0).abs() < 1e-9);
    assert!((steep.knots.last().unwrap().1.to_degrees() - 145.0).abs() < 1e-9, "{:?}", steep.knots.last());
    // A re-plan from the file's settings ends there too.
    let mut b = sb_model::Params::<f64>::builder();
    b.sigma_s = 8.0;
    let again = sb_control::planner::plan(&b.build().unwrap(), &sb_model::Stair::residential(), &steep.settings.unwrap()).unwrap();
    assert!((again.path.alpha().last().unwrap().to_degrees() - 145.0).abs() < 1e-9);
    std::fs::remove_file(&file).unwrap();
    // Held to a start (the transfer's touch, issue 16): written, read back, and absent before.
    assert_eq!(steep.settings.unwrap().start_alpha, None);
    let (code, out, err) = cli(&["plan", "--param", "sigma_S=8", "--end-clearance", "0", "--end-alpha-min", "146", "--start-alpha", "162", "--out", f]);
    assert_eq!(code, 0, "{out}{err}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("start_alpha_deg = 162"), "{text}");
    let started = switchblade::sim::plan_file::parse(&text, sb_model::ParamsBuilder::default()).unwrap();
    assert!((started.settings.unwrap().start_alpha.unwrap().to_degrees() - 162.0).abs() < 1e-9);
    assert!((started.knots[0].1.to_degrees() - 162.0).abs() < 1e-9, "{:?}", started.knots[0]);
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn bad_plan_files_are_named() {
    let bad = temp("bad.toml");
    let b = bad.to_str().unwrap();
    std::fs::write(&bad, "[stair]\nrise = 0.178\nrun = 0.279\n[path]\nw = [0.1, 0.2]\nalpha_deg = [130.0]\n").unwrap();
    let (code, _, err) = cli(&["climb", "--plan", b, "--quiet"]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.toml") && err.contains("must pair up"), "{err}");
    std::fs::write(&bad, "[stair]\nrise = 0.178\nrun = 0.279\n[path]\nw = [0.1, 0.2, 0.15]\nalpha_deg = [130.0, 130.0, 130.0]\n").unwrap();
    let (code, _, err) = cli(&["climb", "--plan", b, "--quiet"]);
    assert_eq!(code, 2);
    assert!(err.contains("strictly one way"), "{err}");
    std::fs::write(&bad, "[stair]\nrise = 0.178\n").unwrap();
    let (code, _, err) = cli(&["climb", "--plan", b, "--quiet"]);
    assert_eq!(code, 2);
    assert!(err.contains("run") || err.contains("path"), "{err}");
    let (code, _, err) = cli(&["traverse", "--plan", b]);
    assert_eq!(code, 2);
    assert!(err.contains("--plan flies a climb or a descent"), "{err}");
    let (code, _, err) = cli(&["climb", "--plan", "/nonexistent/plan.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read /nonexistent/plan.toml"), "{err}");
    std::fs::remove_file(&bad).unwrap();
}

#[test]
fn study_reports_and_writes_its_tables() {
    let dir = temp("study");
    let d = dir.to_str().unwrap();
    let (code, out, err) = cli(&["study", "--singles", "--seeds", "1", "--draws", "1", "--out", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("- Table I: margin 0.001, seeds 1/1"), "{out}");
    assert!(out.contains("| sigma_S x2 | 0.69 | 0.501 | sprocket motor |"), "{out}");
    let csv = std::fs::read_to_string(dir.join("candidates.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 1 + 24, "header, Table I, 24 single changes");
    let map = std::fs::read_to_string(dir.join("margin_map.csv")).unwrap();
    assert_eq!(map.lines().count(), 1 + 6 * 10 * 11);
    assert!(std::fs::read_to_string(dir.join("design_study.md")).unwrap().contains("Design study"));
    let (code, _, err) = cli(&["study", "--rise", "0.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("impossible stair"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
