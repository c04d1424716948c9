//! From segments to the identified table: regressor → unbounded fit (faer) → bounded fit
//! (clarabel) → parameter file.

use std::fmt::Write as _;

use sb_model::{Params, ParamsBuilder};

use crate::IdentError;
use crate::bounded;
use crate::least_squares::{self, LeastSquares};
use crate::recording::Segment;
use crate::regressor::{Regressor, RegressorSettings, build_all};
use crate::unknowns::{Bound, COUNT, POSITIVE_FLOOR, Unknown};

/// Settings of an identification.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentSettings {
    /// How rows are formed.
    pub regressor: RegressorSettings,
    /// Relative singular-value threshold of the rank test (default 1e-6).
    pub rank_tol: f64,
    /// Parameters held at their value in the base parameters instead of identified.
    pub fixed: Vec<Unknown>,
}

impl Default for IdentSettings {
    fn default() -> Self {
        Self {
            regressor: RegressorSettings::default(),
            rank_tol: 1e-6,
            fixed: Vec::new(),
        }
    }
}

/// The identified parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Identification {
    /// Unbounded least-squares estimates, by [`Unknown::index`] (fixed ones: their value).
    pub unbounded: [f64; COUNT],
    /// Asymptotic standard deviations of the unbounded estimates (0 for fixed ones).
    pub sigma: [f64; COUNT],
    /// Bounded (physical) estimates.
    pub bounded: [f64; COUNT],
    /// Which were held fixed.
    pub fixed: [bool; COUNT],
    /// Which bounded estimates sit on their bound (the unbounded one was outside it).
    pub at_bound: [bool; COUNT],
    /// Rows in the regressor.
    pub rows: usize,
    /// Windows used, [supported, edge].
    pub windows: [usize; 2],
    /// Kinds of equation with their row count and residual RMS [N·m].
    pub kinds: Vec<(String, usize, f64)>,
    /// The unbounded fit's details (condition numbers, singular values).
    pub fit: LeastSquares,
    /// The base parameters (measured masses and lengths).
    pub base: ParamsBuilder,
}

impl Identification {
    /// The base parameters with the bounded estimates; μ_s and c_s (stiction bounds, which
    /// sliding data cannot give) set equal to the identified μ_k and c_T, as Table I's defaults
    /// are.
    #[must_use]
    pub fn builder(&self) -> ParamsBuilder {
        let mut b = self.base;
        for u in Unknown::ALL {
            u.set(&mut b, self.bounded[u.index()]);
        }
        b.mu_s = b.mu_k;
        b.c_s = b.c_t;
        b
    }

    /// The identified table as text: unbounded ± 2σ, bounded, and the fit's figures. With
    /// `truth`, a column of relative errors of the bounded estimates.
    #[must_use]
    pub fn table(&self, truth: Option<&ParamsBuilder>) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{:<8} {:>12} {:>12} {:>8} {:>12}  {:<6}{}",
            "param",
            "LS",
            "± 2σ",
            "2σ/|p|",
            "bounded",
            "unit",
            if truth.is_some() {
                "      truth   error"
            } else {
                ""
            }
        );
        for u in Unknown::ALL {
            let i = u.index();
            let rel = 2.0 * self.sigma[i] / self.unbounded[i].abs();
            let note = if self.fixed[i] {
                " (fixed)"
            } else if self.at_bound[i] {
                " (at bound)"
            } else if self.bounded[i] != self.unbounded[i] {
                " (refit with bounds)"
            } else {
                ""
            };
            let _ = write!(
                s,
                "{:<8} {:>12.5e} {:>12.3e} {:>7.2}% {:>12.5e}  {:<6}",
                u.name(),
                self.unbounded[i],
                2.0 * self.sigma[i],
                100.0 * rel,
                self.bounded[i],
                u.unit()
            );
            if let Some(t) = truth {
                let tv = u.get(t);
                if tv == 0.0 {
                    let _ = write!(s, " {tv:>11.4e} {:>7}", "n/a");
                } else {
                    let _ = write!(
                        s,
                        " {tv:>11.4e} {:>6.2}%",
                        100.0 * (self.bounded[i] - tv) / tv.abs()
                    );
                }
            }
            let _ = writeln!(s, "{note}");
        }
        let _ = writeln!(
            s,
            "rows {} ({} supported + {} edge windows); condition number {:.3e} (column-scaled), {:.3e} (raw)",
            self.rows,
            self.windows[0],
            self.windows[1],
            self.fit.condition_number,
            self.fit.condition_number_raw
        );
        for (name, n, rms) in &self.kinds {
            let _ = writeln!(s, "  {name:<32} {n:>6} rows  residual RMS {rms:.3e} N·m");
        }
        let _ = writeln!(
            s,
            "± 2σ: asymptotic, from the residual variance and (AᵀWA)⁻¹; ignores the differentiator's correlation"
        );
        s
    }

    /// The parameter file (sb-sim's format) with a header and a `[two_sigma]` section.
    #[must_use]
    pub fn file(&self, header: &str) -> String {
        let mut text = sb_sim::params_file::format(&self.builder(), header);
        text.push_str("\n# unbounded least squares, asymptotic 2-sigma (not read as parameters)\n[two_sigma]\n");
        for u in Unknown::ALL {
            let _ = writeln!(text, "{} = {}", u.name(), sb_sim::params_file::toml_float(2.0 * self.sigma[u.index()]));
        }
        text
    }
}

/// Identifies the eleven parameters from `segments`, with masses and lengths from `base`.
///
/// # Errors
/// [`IdentError::NoData`] without windows, [`IdentError::Unidentifiable`] when the data do not
/// excite every free parameter, [`IdentError::Param`] for invalid base parameters,
/// [`IdentError::Solver`] if Clarabel fails.
///
/// # Example
/// Record the two excitation runs of a simulated Table I robot (short, ideal sensors), read the
/// log back and identify: the eleven figures come back to within 2 %.
/// ```
/// use sb_ident::excitation::{ExciteSettings, excite};
/// use sb_ident::identify::{IdentSettings, identify};
/// use sb_ident::recording::{Setup, Source, read};
/// use sb_model::ParamsBuilder;
/// let path = std::env::temp_dir().join(format!("sb-doc-ident-{}.mcap", std::process::id()));
/// let settings = ExciteSettings { supported_duration: 3.0, edge_duration: 4.0, ideal_sensors: true, ..ExciteSettings::default() };
/// excite(&settings).unwrap().write(&path).unwrap();
/// let table_one = ParamsBuilder::default();
/// let p = table_one.build::<f64>().unwrap();
/// let segments = read(&path, Source::Estimate, &p, Setup::Edge).unwrap();
/// let id = identify(&segments, &table_one, &IdentSettings::default()).unwrap();
/// let found = id.builder();
/// for name in ["sigma_S", "zeta_S", "sigma_T", "J_TM", "J_C", "J_T", "mu_k", "c_T"] {
///     let (v, t) = (found.get(name).unwrap(), table_one.get(name).unwrap());
///     assert!((v - t).abs() < 0.02 * t, "{name}: {v} vs {t}");
/// }
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn identify(
    segments: &[Segment],
    base: &ParamsBuilder,
    settings: &IdentSettings,
) -> Result<Identification, IdentError> {
    let p: Params<f64> = base.build().map_err(IdentError::Param)?;
    let reg = build_all(&p, segments, &settings.regressor);
    identify_rows(&reg, base, settings)
}

/// [`identify`] from a regressor already built.
///
/// # Errors
/// As [`identify`].
pub fn identify_rows(
    reg: &Regressor,
    base: &ParamsBuilder,
    settings: &IdentSettings,
) -> Result<Identification, IdentError> {
    if reg.is_empty() {
        return Err(IdentError::NoData(
            "no complete window in the logs (each needs window + 1 consecutive samples)".into(),
        ));
    }
    let fixed: [bool; COUNT] = Unknown::ALL.map(|u| settings.fixed.contains(&u));
    let free: Vec<Unknown> = Unknown::ALL
        .into_iter()
        .filter(|u| !fixed[u.index()])
        .collect();
    let base_vals = crate::unknowns::vector_of(base);
    let a: Vec<Vec<f64>> = reg
        .a
        .iter()
        .map(|row| free.iter().map(|u| row[u.index()]).collect())
        .collect();
    let b: Vec<f64> = reg
        .a
        .iter()
        .zip(&reg.b)
        .map(|(row, bi)| {
            bi - Unknown::ALL
                .iter()
                .filter(|u| fixed[u.index()])
                .map(|u| row[u.index()] * base_vals[u.index()])
                .sum::<f64>()
        })
        .collect();
    let fit = least_squares::solve(&a, &b, &reg.kind, reg.kinds.len(), settings.rank_tol).map_err(
        |d| {
            let unexcited = d.zero_columns.iter().map(|&j| free[j].name()).collect();
            let combos = d
                .directions
                .iter()
                .map(|(rel, coeffs)| {
                    let terms: Vec<String> = coeffs
                        .iter()
                        .map(|&(j, c)| format!("{c:+.2}·{}", free[j].name()))
                        .collect();
                    (*rel, terms.join(" "))
                })
                .collect();
            IdentError::Unidentifiable {
                unexcited,
                combinations: combos,
                rows: reg.len(),
            }
        },
    )?;
    let lower: Vec<f64> = free
        .iter()
        .map(|u| match u.bound() {
            Bound::Positive => POSITIVE_FLOOR,
            Bound::NonNegative => 0.0,
        })
        .collect();
    let bounded_free = if fit.x.iter().zip(&lower).all(|(x, l)| x >= l) {
        fit.x.clone()
    } else {
        bounded::solve(&a, &b, &fit.weights, &fit.scale, &lower).map_err(IdentError::Solver)?
    };
    // Interior-point solutions sit a hair above an active bound: snap those to it.
    let bounded_free: Vec<f64> = bounded_free
        .iter()
        .zip(&lower)
        .zip(&fit.sigma)
        .map(|((&x, &l), &sd)| if x - l < 1e-4 * sd { l } else { x })
        .collect();
    let mut at_bound = [false; COUNT];
    for (j, u) in free.iter().enumerate() {
        at_bound[u.index()] = bounded_free[j] == lower[j] && fit.x[j] < lower[j];
    }
    let mut unbounded = base_vals;
    let mut sigma = [0.0; COUNT];
    let mut bounded = base_vals;
    for (j, u) in free.iter().enumerate() {
        unbounded[u.index()] = fit.x[j];
        sigma[u.index()] = fit.sigma[j];
        bounded[u.index()] = bounded_free[j];
    }
    let kinds = reg
        .kinds
        .iter()
        .enumerate()
        .map(|(k, name)| (name.clone(), fit.kind_rows[k], fit.kind_rms[k]))
        .collect();
    Ok(Identification {
        unbounded,
        sigma,
        bounded,
        fixed,
        at_bound,
        rows: reg.len(),
        windows: reg.windows,
        kinds,
        fit,
        base: *base,
    })
}
