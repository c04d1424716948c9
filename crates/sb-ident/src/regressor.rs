//! The regressor: equations of motion integrated over short windows, linear in the eleven
//! unknowns, projected onto the null space of the constraints.
//!
//! **The equation.** With the inertias split off, M(q) = M_k(q) + M_J where M_J holds only the
//! identified inertias (constant: J_S + J_SM and −J_SM in the φ/θ block, J_T + J_TM and −J_TM in
//! the α/θ block, J_C + J_SM + J_TM at θθ) and M_k(q) only masses and lengths. Eq (8) reads
//!
//! M_J q̈ − B[Σu − Z q̇] − δP/δq̇ + (M_k q̈ + F) = Aᵀλ.
//!
//! Everything on the left except the bracket (M_k q̈ + F) is linear in
//! p = (σ_S, ζ_S, σ_T, ζ_T, J_SM, J_TM, J_C, J_T, J_S, μ_k, c_T) with coefficients that are
//! linear in q̈, u, q̇ and the friction signs; (M_k q̈ + F) is known from masses and lengths.
//!
//! **Windows (the time integration).** Rather than evaluate at an instant (where the ZOH command
//! jumps and q̈ is discontinuous), each row is the equation weighted by a triangular test
//! function φ(t) = 1 − |t − t_b|/T over [t_b − T, t_b + T], T = K h (K control intervals), and
//! divided by ∫φ = T. Integrating by parts moves the time derivatives onto φ:
//! - inertia terms: (1/T)∫ φ J q̈ = J (q_a − 2 q_b + q_c)/T², **exact, from positions only** —
//!   this is the smoothing differentiator: the acceleration averaged with a triangular kernel of
//!   half-width T, i.e. the second difference of the measured positions at step T;
//! - back-EMF terms: (1/T)∫ φ ζ q̇ = ζ [∫_b^c q − ∫_a^b q]/T², by the trapezoid rule with the
//!   Euler–Maclaurin end correction −(h²/12)(q̇_a − 2 q̇_b + q̇_c) (without it the sprocket loop,
//!   whose time constant (J_S + J_SM)/ζ_S = 16 ms is close to h, is biased by ~3 %);
//! - commands: (1/T)∫ φ σ u = σ Σᵢ uᵢ h φ(t_{i+½})/T, exact for a ZOH;
//! - friction: sgn is constant in the window when the contact slides one way throughout (see
//!   below); the tread normal force N(α) is φ-weighted by the trapezoid rule;
//! - the known part, by Lagrange's form M_k q̈ + F = d/dt(M_k q̇) + g(q, q̇) with
//!   g = F − Ṁ_k q̇ (= ∂V/∂q − ∂T/∂q, free of the unknown inertias):
//!   (1/T)∫ φ (M_k q̈ + F) = [∫_b^c M_k q̇ − ∫_a^b M_k q̇]/T² + (1/T)∫ φ g, with
//!   ∫ M_k(q) q̇ dt = ∫ M_k(q) dq by the midpoint rule along the sampled path.
//!
//! Velocities enter only the small terms (the end correction, the Coriolis part of g, the
//! sliding test): the logged ones, or Savitzky–Golay slopes of the positions
//! ([`crate::differentiator`]). Windows are centred every K samples (half-overlapping).
//!
//! **Constraint forces and stiction.** Each window's 4-vector equation is premultiplied by Sᵀ, a
//! basis of the null space of the constraints whose forces are unknown:
//! - on the edge always the no-slip row A₁ (eq 7); on the fixture ẇ = 0 and α̇ = 0;
//! - a contact's friction is kept, with its sign, only when the contact **slides one way in every
//!   sample of the window** (|relative rate| > `slide_threshold`, same sign). Otherwise its
//!   force — stiction of unknown size, or friction of unknown sign — lies along its constraint row
//!   (A₂ = (0, 1, −1, 0) for the treads, A₃ = (0, 0, 1, −1) for the chassis) and is eliminated by
//!   adding that row to the projection. That equation holds whether the contact is stuck or not,
//!   so no sample is misused and the stick/slip instants need not be known.
//!
//! The bases are sb-model's (`basis_columns`: NS, T, C, TC) on the edge, and
//! {e_φ, e_θ} (chassis sliding) or {e_φ} on the fixture.
//!
//! **The fixture's tread friction (modelling assumption).** With the treads off the ground
//! nothing presses them onto the tread assemblies: the normal force of eq (2) is zero there, so
//! the tread friction is zero on the fixture (belt-tension drag is not in the paper's model) and
//! μ_k is identified from the edge runs only, with the paper's normal force m g / sin α (or the
//! static one, as `Params::normal_force` says) — the same model the simulator uses.

use nalgebra::{Matrix4, SMatrix, Vector4};
use sb_model::constraints::{Mode, basis_columns};
use sb_model::friction::tread_friction_bound;
use sb_model::{Coords, Params, bias_vector, mass_matrix};

use crate::differentiator::savitzky_golay_slope;
use crate::recording::{Segment, Setup};
use crate::unknowns::{COUNT, Unknown};

/// Where the velocities at the window ends come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Differentiator {
    /// The logged rates (estimator velocities, or the true q̇ from `/state`).
    Logged,
    /// Savitzky–Golay slopes of the logged positions, half-width m samples.
    SavitzkyGolay {
        /// Half-width m \[samples\].
        half_width: usize,
    },
}

/// How rows are formed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegressorSettings {
    /// Half-width K of the triangular window [control intervals] (default 4: 40 ms at 100 Hz).
    pub window: usize,
    /// Smallest |relative rate| counted as sliding [rad/s] (default 0.05).
    pub slide_threshold: f64,
    /// Velocity source (default: logged).
    pub differentiator: Differentiator,
}

impl Default for RegressorSettings {
    fn default() -> Self {
        Self {
            window: 4,
            slide_threshold: 0.05,
            differentiator: Differentiator::Logged,
        }
    }
}

/// The stacked equations A p = b, with the kind of each row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Regressor {
    /// Rows of A, one coefficient per [`Unknown`] [N·m per unit of the parameter].
    pub a: Vec<[f64; COUNT]>,
    /// Right-hand sides [N·m].
    pub b: Vec<f64>,
    /// Index into [`Self::kinds`] of each row.
    pub kind: Vec<usize>,
    /// Equation kinds ("edge NS spin", "supported chassis", ...), for weighting and reports.
    pub kinds: Vec<String>,
    /// Windows used, per setup: [supported, edge].
    pub windows: [usize; 2],
}

impl Regressor {
    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.b.len()
    }

    /// Whether there are no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.b.is_empty()
    }

    fn push(&mut self, kind: &str, a: [f64; COUNT], b: f64) {
        let k = match self.kinds.iter().position(|s| s == kind) {
            Some(k) => k,
            None => {
                self.kinds.push(kind.to_owned());
                self.kinds.len() - 1
            }
        };
        self.a.push(a);
        self.b.push(b);
        self.kind.push(k);
    }

    /// Appends another regressor's rows.
    pub fn extend(&mut self, other: &Regressor) {
        for i in 0..other.len() {
            self.push(&other.kinds[other.kind[i]], other.a[i], other.b[i]);
        }
        self.windows[0] += other.windows[0];
        self.windows[1] += other.windows[1];
    }
}

/// The part of M(q) that holds the identified inertias (constant), for parameters `p`.
#[must_use]
pub fn inertia_part(p: &Params<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m[(1, 1)] = p.j_s() + p.j_sm();
    m[(1, 3)] = -p.j_sm();
    m[(3, 1)] = -p.j_sm();
    m[(2, 2)] = p.j_t() + p.j_tm();
    m[(2, 3)] = -p.j_tm();
    m[(3, 2)] = -p.j_tm();
    m[(3, 3)] = p.j_c() + p.j_sm() + p.j_tm();
    m
}

/// M_k(q): the mass matrix without the identified inertias (masses and lengths only).
#[must_use]
pub fn known_mass_matrix(p: &Params<f64>, q: &Coords<f64>) -> Matrix4<f64> {
    mass_matrix(p, q) - inertia_part(p)
}

/// g(q, q̇) = F(q, q̇) − Ṁ(q, q̇) q̇ = ∂V/∂q − ∂T/∂q [N, N·m], with Ṁ = Σᵢ ∂M/∂qᵢ q̇ᵢ by a
/// central difference along q̇ (M is a trigonometric polynomial in q; the error is ~1e-10).
#[must_use]
pub fn lagrange_remainder(p: &Params<f64>, q: &Coords<f64>, qd: &Coords<f64>) -> Coords<f64> {
    let eps = 1e-5;
    let m_dot = (mass_matrix(p, &(q + qd * eps)) - mass_matrix(p, &(q - qd * eps))) / (2.0 * eps);
    bias_vector(p, q, qd) - m_dot * qd
}

/// Builds the rows of one segment. `p` carries the measured masses and lengths (its inertias
/// and motor and friction values are not used).
#[must_use]
pub fn build(p: &Params<f64>, seg: &Segment, settings: &RegressorSettings) -> Regressor {
    let mut out = Regressor::default();
    let k_win = settings.window.max(1);
    let n = seg.samples.len();
    let h = seg.step();
    let margin = 2; // extra samples each side in the sliding test
    if n < 2 * k_win + 1 + 2 * margin || !(h > 0.0) {
        return out;
    }
    let supported = matches!(seg.setup, Setup::Supported { .. });
    // Velocities (only for the small Coriolis terms and the sliding test).
    let mut qd: Vec<Coords<f64>> = seg.samples.iter().map(|s| s.qd).collect();
    if let Differentiator::SavitzkyGolay { half_width } = settings.differentiator {
        for c in 0..4 {
            let x: Vec<f64> = seg.samples.iter().map(|s| s.q[c]).collect();
            for (i, vi) in savitzky_golay_slope(&x, h, half_width)
                .into_iter()
                .enumerate()
            {
                qd[i][c] = vi;
            }
        }
        if supported {
            for v in &mut qd {
                v[0] = 0.0;
                v[2] = 0.0;
            }
        }
    }
    let q: Vec<Coords<f64>> = seg.samples.iter().map(|s| s.q).collect();
    let t: Vec<f64> = seg.samples.iter().map(|s| s.t).collect();
    let g: Vec<Coords<f64>> = (0..n)
        .map(|i| lagrange_remainder(p, &q[i], &qd[i]))
        .collect();
    let normal: Vec<f64> = if supported {
        vec![0.0; n]
    } else {
        q.iter()
            .map(|qi| tread_friction_bound(p, qi[2], 1.0))
            .collect()
    };
    // Known momentum integrated over each sample interval: ∫ M_k(q) q̇ dt = ∫ M_k(q) dq, by the
    // midpoint rule along the path.
    let momentum_step: Vec<Coords<f64>> = (0..n - 1)
        .map(|i| known_mass_matrix(p, &((q[i] + q[i + 1]) * 0.5)) * (q[i + 1] - q[i]))
        .collect();
    let setup_index = usize::from(!supported);
    let mut b0 = k_win + margin;
    while b0 + k_win + margin < n {
        let (a0, c0) = (b0 - k_win, b0 + k_win);
        let big_t = k_win as f64 * h;
        let hat = |ti: f64| (1.0 - (ti - t[b0]).abs() / big_t).max(0.0);
        // (1/T)∫ φ f dt by the trapezoid rule on the samples.
        let weighted = |f: &dyn Fn(usize) -> f64| {
            let mut s = 0.0;
            for i in a0..c0 {
                s += 0.5 * (hat(t[i]) * f(i) + hat(t[i + 1]) * f(i + 1)) * (t[i + 1] - t[i]);
            }
            s / big_t
        };
        // (1/T)∫ φ ẋ dt = (1/T²)[∫_b^c x − ∫_a^b x] for x = f(i), by the trapezoid rule with the
        // Euler–Maclaurin end correction −(h²/12)[ẋ] on each half (ẋ = fd(i)): the plain rule's
        // error is ~ζ h²/(12 J τ) of the inertia term, 3 % for the sprocket loop at 100 Hz.
        let rate = |f: &dyn Fn(usize) -> f64, fd: &dyn Fn(usize) -> f64| {
            let mut s = 0.0;
            for i in a0..c0 {
                let piece = 0.5 * (f(i) + f(i + 1)) * (t[i + 1] - t[i]);
                s += if i < b0 { -piece } else { piece };
            }
            s -= h * h / 12.0 * (fd(a0) - 2.0 * fd(b0) + fd(c0));
            s / (big_t * big_t)
        };
        // (1/T)∫ φ ẍ dt = (x_a − 2 x_b + x_c)/T², exact.
        let accel = |f: &dyn Fn(usize) -> f64| (f(a0) - 2.0 * f(b0) + f(c0)) / (big_t * big_t);
        let sign_of = |f: &dyn Fn(usize) -> f64| -> f64 {
            let th = settings.slide_threshold;
            let range = a0 - margin..=c0 + margin;
            if range.clone().all(|i| f(i) > th) {
                1.0
            } else if range.clone().all(|i| f(i) < -th) {
                -1.0
            } else {
                0.0
            }
        };
        let s_tread = if supported {
            0.0
        } else {
            sign_of(&|i| qd[i][1] - qd[i][2])
        };
        let s_chassis = sign_of(&|i| qd[i][2] - qd[i][3]);
        let mut u_mean = [0.0; 2];
        for i in a0..c0 {
            let w = hat(0.5 * (t[i] + t[i + 1])) * (t[i + 1] - t[i]) / big_t;
            u_mean[0] += seg.samples[i].u[0] * w;
            u_mean[1] += seg.samples[i].u[1] * w;
        }
        let d = |c: usize| accel(&|i| q[i][c]);
        let n_mean = weighted(&|i| normal[i]);
        let zs = rate(&|i| q[i][3] - q[i][1], &|i| qd[i][3] - qd[i][1]); // weighted mean of θ̇ − φ̇
        let zt = rate(&|i| q[i][3] - q[i][2], &|i| qd[i][3] - qd[i][2]); // weighted mean of θ̇ − α̇
        // Columns Y (4 × 11).
        let mut y = SMatrix::<f64, 4, COUNT>::zeros();
        let mut col = |u: Unknown, v: Vector4<f64>| y.set_column(u.index(), &v);
        col(Unknown::JS, Vector4::new(0.0, d(1), 0.0, 0.0));
        col(
            Unknown::JSm,
            Vector4::new(0.0, d(1) - d(3), 0.0, d(3) - d(1)),
        );
        col(
            Unknown::JTm,
            Vector4::new(0.0, 0.0, d(2) - d(3), d(3) - d(2)),
        );
        col(Unknown::JT, Vector4::new(0.0, 0.0, d(2), 0.0));
        col(Unknown::JC, Vector4::new(0.0, 0.0, 0.0, d(3)));
        col(
            Unknown::SigmaS,
            Vector4::new(0.0, u_mean[0], 0.0, -u_mean[0]),
        );
        col(Unknown::ZetaS, Vector4::new(0.0, -zs, 0.0, zs));
        col(
            Unknown::SigmaT,
            Vector4::new(0.0, 0.0, u_mean[1], -u_mean[1]),
        );
        col(Unknown::ZetaT, Vector4::new(0.0, 0.0, -zt, zt));
        col(
            Unknown::MuK,
            Vector4::new(0.0, n_mean * s_tread, -n_mean * s_tread, 0.0),
        );
        col(Unknown::CT, Vector4::new(0.0, 0.0, s_chassis, -s_chassis));
        // Known part: (1/T)∫ φ d/dt(M_k q̇) = (1/T²)[∫_b^c M_k q̇ − ∫_a^b M_k q̇], plus (1/T)∫ φ g.
        let mut known = Coords::from_fn(|c, _| weighted(&|i| g[i][c]));
        for (i, m) in momentum_step.iter().enumerate().take(c0).skip(a0) {
            let signed = if i < b0 { -m } else { *m };
            known += signed / (big_t * big_t);
        }
        let rhs = -known;
        // Projection.
        let tread_free = s_tread != 0.0;
        let chassis_free = s_chassis != 0.0;
        let (basis, names, mode_name): (Vec<Vector4<f64>>, Vec<&str>, &str) = if supported {
            let e_phi = Vector4::new(0.0, 1.0, 0.0, 0.0);
            let e_theta = Vector4::new(0.0, 0.0, 0.0, 1.0);
            if chassis_free {
                (vec![e_phi, e_theta], vec!["sprocket", "chassis"], "sliding")
            } else {
                (vec![e_phi], vec!["sprocket"], "held")
            }
        } else {
            let mode = Mode::from_stiction(!tread_free, !chassis_free);
            let s = basis_columns(p, mode, false);
            let names: &[&str] = match mode {
                Mode::NoSlip => &["spin", "roll", "chassis"],
                Mode::Tread => &["together", "chassis"],
                Mode::Chassis => &["spin", "roll+chassis"],
                Mode::TreadChassis => &["all"],
            };
            (
                (0..mode.dof()).map(|j| s.column(j).into_owned()).collect(),
                names.to_vec(),
                mode.name(),
            )
        };
        for (s, name) in basis.iter().zip(names) {
            let row = s.transpose() * y;
            let mut a = [0.0; COUNT];
            for (j, aj) in a.iter_mut().enumerate() {
                *aj = row[j];
            }
            out.push(
                &format!("{} {} {}", seg.setup.name(), mode_name, name),
                a,
                s.dot(&rhs),
            );
        }
        out.windows[setup_index] += 1;
        b0 += k_win;
    }
    out
}

/// Rows of every segment.
#[must_use]
pub fn build_all(p: &Params<f64>, segments: &[Segment], settings: &RegressorSettings) -> Regressor {
    let mut out = Regressor::default();
    for s in segments {
        out.extend(&build(p, s, settings));
    }
    out
}
