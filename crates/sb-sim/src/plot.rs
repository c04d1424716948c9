//! Minimal SVG line charts of a run, so the CLI can draw its plots without Python.
//!
//! One file per chart, each a column of panels sharing the time axis, with labelled axes and
//! units. For publication figures use the Python package (`python -m switchblade.figures`).

use std::fmt::Write as _;
use std::path::Path;

use crate::trace::Trace;

/// One panel: a y label with units and its series (legend name, values).
struct Panel<'a> {
    label: &'a str,
    series: Vec<(&'a str, Vec<f64>)>,
}

const COLORS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];

fn chart(title: &str, t: &[f64], panels: &[Panel<'_>]) -> String {
    let (w, ph, left, top) = (900.0, 180.0, 80.0, 40.0);
    let h = top + ph * panels.len() as f64 + 50.0;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/><text x="{}" y="22" font-size="15" text-anchor="middle">{title}</text>"#,
        w / 2.0
    );
    let t0 = t.first().copied().unwrap_or(0.0);
    let t1 = t.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
    let pw = w - left - 30.0;
    for (k, panel) in panels.iter().enumerate() {
        let y0 = top + ph * k as f64;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, v) in &panel.series {
            for x in v.iter().filter(|x| x.is_finite()) {
                lo = lo.min(*x);
                hi = hi.max(*x);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        if hi - lo < 1e-12 {
            lo -= 0.5;
            hi += 0.5;
        }
        let pad = 0.05 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let sx = |x: f64| left + (x - t0) / (t1 - t0) * pw;
        let sy = |v: f64| y0 + 10.0 + (hi - v) / (hi - lo) * (ph - 30.0);
        let _ = write!(
            s,
            r##"<rect x="{left}" y="{}" width="{pw}" height="{}" fill="none" stroke="#888"/><text x="{}" y="{}" transform="rotate(-90 {} {})" text-anchor="middle">{}</text><text x="{}" y="{}" text-anchor="end">{:.3}</text><text x="{}" y="{}" text-anchor="end">{:.3}</text>"##,
            y0 + 10.0,
            ph - 30.0,
            18.0,
            y0 + ph / 2.0,
            18.0,
            y0 + ph / 2.0,
            panel.label,
            left - 4.0,
            y0 + 16.0,
            hi,
            left - 4.0,
            y0 + ph - 20.0,
            lo
        );
        for (j, (name, v)) in panel.series.iter().enumerate() {
            let color = COLORS[j % COLORS.len()];
            s.push_str(r#"<polyline fill="none" stroke-width="1.2" stroke=""#);
            s.push_str(color);
            s.push_str(r#"" points=""#);
            for (x, y) in t.iter().zip(v) {
                if y.is_finite() {
                    let _ = write!(s, "{:.1},{:.1} ", sx(*x), sy(*y));
                }
            }
            s.push_str(r#""/>"#);
            let _ = write!(s, r#"<text x="{}" y="{}" fill="{color}">{name}</text>"#, left + 8.0 + 140.0 * j as f64, y0 + 24.0);
        }
    }
    let _ = write!(
        s,
        r#"<text x="{left}" y="{}">{t0:.1}</text><text x="{}" y="{}" text-anchor="end">{t1:.1}</text><text x="{}" y="{}" text-anchor="middle">time t [s]</text></svg>"#,
        h - 28.0,
        left + pw,
        h - 28.0,
        left + pw / 2.0,
        h - 12.0
    );
    s
}

/// Writes `state.svg` (tread displacement, angles, rates) and `command.svg` (commands and
/// contact mode) into `dir`. Returns the paths written.
///
/// # Errors
/// I/O errors.
pub fn write_plots(dir: &Path, title: &str, tr: &Trace) -> std::io::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let col = |f: &dyn Fn(usize) -> f64| (0..tr.t.len()).map(f).collect::<Vec<f64>>();
    let state = chart(
        &format!("{title}: state"),
        &tr.t,
        &[
            Panel {
                label: "tread φ−α [rad]",
                series: vec![
                    ("φ−α", col(&|i| tr.q[i][1] - tr.q[i][2])),
                    ("(φ−α)*", col(&|i| tr.x_ref[i][0] - tr.x_ref[i][1])),
                ],
            },
            Panel {
                label: "angles [rad]",
                series: vec![
                    ("α", col(&|i| tr.q[i][2])),
                    ("α*", col(&|i| tr.x_ref[i][1])),
                    ("θ", col(&|i| tr.q[i][3])),
                    ("θ*", col(&|i| tr.x_ref[i][2])),
                ],
            },
            Panel { label: "tread rate [rad/s]", series: vec![("φ̇−α̇", col(&|i| tr.qd[i][1] - tr.qd[i][2]))] },
            Panel { label: "w [m]", series: vec![("w", col(&|i| tr.q[i][0]))] },
        ],
    );
    let mode_code = |i: usize| tr.mode[i].index() as f64;
    let command = chart(
        &format!("{title}: commands"),
        &tr.t,
        &[
            Panel { label: "u₁ [-]", series: vec![("u₁", col(&|i| tr.u[i][0])), ("u_F1", col(&|i| tr.u_friction[i][0]))] },
            Panel { label: "u₂ [-]", series: vec![("u₂", col(&|i| tr.u[i][1]))] },
            Panel { label: "mode (0 NS,1 T,2 C,3 TC)", series: vec![("mode", col(&mode_code))] },
        ],
    );
    let paths = vec![dir.join("state.svg"), dir.join("command.svg")];
    std::fs::write(&paths[0], state)?;
    std::fs::write(&paths[1], command)?;
    Ok(paths)
}
