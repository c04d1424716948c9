//! SVG line charts of a run, so the CLI can draw its plots without Python (`--plots DIR`), drawn
//! by the `plotters` crate (SVG backend only: no font or C libraries; the viewer renders the
//! text).
//!
//! One file per chart, each a column of panels sharing the time axis, with tick marks and
//! values on both axes, labelled axes with units, and a legend. A long run is decimated to at
//! most [`MAX_POINTS`] points per series, keeping each bucket's minimum and maximum, so a peak
//! stays visible. For publication figures use the Python package (`python -m switchblade.figures`).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::trace::Trace;

/// Most points a series keeps in a chart (pairs of each bucket's min and max beyond this).
pub const MAX_POINTS: usize = 4000;

/// One panel: a y label with units and its series (legend name, values).
struct Panel<'a> {
    label: &'a str,
    series: Vec<(&'a str, Vec<f64>)>,
}

const COLORS: [RGBColor; 4] = [RGBColor(0x1f, 0x77, 0xb4), RGBColor(0xd6, 0x27, 0x28), RGBColor(0x2c, 0xa0, 0x2c), RGBColor(0x94, 0x67, 0xbd)];

/// (t, v) with the non-finite values dropped, decimated to at most [`MAX_POINTS`]: within each
/// bucket the minimum and the maximum, in time order.
#[must_use]
pub fn decimate(t: &[f64], v: &[f64]) -> Vec<(f64, f64)> {
    let points: Vec<(f64, f64)> = t.iter().zip(v).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y)).collect();
    if points.len() <= MAX_POINTS {
        return points;
    }
    let bucket = points.len().div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS);
    for chunk in points.chunks(bucket) {
        let lo = chunk.iter().enumerate().min_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(i, _)| i);
        let hi = chunk.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(i, _)| i);
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// The y range of a panel: its finite values, padded by 5 % (a flat series gets ±0.5).
fn y_range(panel: &Panel<'_>) -> (f64, f64) {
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
    (lo - pad, hi + pad)
}

fn chart(path: &Path, title: &str, t: &[f64], panels: &[Panel<'_>]) -> Result<(), Box<dyn std::error::Error>> {
    let height = 50 + 210 * u32::try_from(panels.len()).unwrap_or(1);
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let t0 = t.first().copied().unwrap_or(0.0);
    let t1 = t.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let (lo, hi) = y_range(panel);
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(20)
            .margin_top(6)
            .x_label_area_size(34)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, lo..hi)?;
        chart
            .configure_mesh()
            .x_desc("time t [s]")
            .y_desc(panel.label)
            .light_line_style(RGBColor(0xee, 0xee, 0xee))
            .label_style(("sans-serif", 12))
            .draw()?;
        for (j, (name, v)) in panel.series.iter().enumerate() {
            let color = COLORS[j % COLORS.len()];
            chart
                .draw_series(LineSeries::new(decimate(t, v), color.stroke_width(1)))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0xaa, 0xaa, 0xaa))
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Writes `state.svg` (tread displacement, angles, rates) and `command.svg` (commands and
/// contact mode) into `dir`. Returns the paths written.
///
/// # Errors
/// I/O errors, and plotters' drawing errors as I/O errors.
pub fn write_plots(dir: &Path, title: &str, tr: &Trace) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let col = |f: &dyn Fn(usize) -> f64| (0..tr.t.len()).map(f).collect::<Vec<f64>>();
    let state = [
        Panel {
            label: "tread φ−α [rad]",
            series: vec![("φ−α", col(&|i| tr.q[i][1] - tr.q[i][2])), ("(φ−α)*", col(&|i| tr.x_ref[i][0] - tr.x_ref[i][1]))],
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
    ];
    let mode_code = |i: usize| tr.mode[i].index() as f64;
    let command = [
        Panel { label: "u₁ [-]", series: vec![("u₁", col(&|i| tr.u[i][0])), ("u_F1", col(&|i| tr.u_friction[i][0]))] },
        Panel { label: "u₂ [-]", series: vec![("u₂", col(&|i| tr.u[i][1]))] },
        Panel { label: "mode (0 NS, 1 T, 2 C, 3 TC)", series: vec![("mode", col(&mode_code))] },
    ];
    let paths = vec![dir.join("state.svg"), dir.join("command.svg")];
    let io = |e: Box<dyn std::error::Error>| std::io::Error::other(e.to_string());
    chart(&paths[0], &format!("{title}: state"), &tr.t, &state).map_err(io)?;
    chart(&paths[1], &format!("{title}: commands"), &tr.t, &command).map_err(io)?;
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_peaks_and_order() {
        let t: Vec<f64> = (0..100_000).map(|i| i as f64 * 1e-3).collect();
        let mut v: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        v[54_321] = 10.0; // a one-sample spike
        v[7] = f64::NAN;
        let d = decimate(&t, &v);
        assert!(d.len() <= MAX_POINTS, "{}", d.len());
        assert!(d.iter().any(|p| p.1 == 10.0), "the spike survives");
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "time order");
        assert!(d.iter().all(|p| p.1.is_finite()));
        let short = decimate(&t[..10], &v[..10]);
        assert_eq!(short.len(), 9, "short series kept whole, NaN dropped");
    }
}
