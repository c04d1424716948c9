//! The floating-base plant on a step edge (issue 16): the bodies of
//! [`sb_model::floating_base`] in z = (x, y, α, φ, θ), held on the edge cylinder by the contact
//! of [`sb_model::edge_contact`], with the edge model's two Coulomb contacts (treads on their
//! assemblies, chassis on the assemblies) stuck or sliding.
//!
//! State y = (z, ż, W_in, W_fric, W_emf) ∈ R¹³: as [`crate::plant`]'s, with z for q.
//!
//! **Dynamics.** M(z) z̈ + h(z, ż) = Q + Aᵀλ with the active rows A of
//! 0. the edge's normal row J_n (the treads pressed on the edge: λ₀ the normal force \[N\]),
//! 1. its tangent row J_t (rolling without slip: λ₁ the friction force along the run \[N\]),
//! 2. tread stiction φ̇ − α̇ = 0 (λ₂ \[N·m\], the edge model's λ₂),
//! 3. chassis stiction α̇ − θ̇ = 0 (λ₃ \[N·m\], the edge model's λ₃),
//!
//! imposed at the acceleration level, A z̈ = −J̇ż − 2ω (A ż) − ω² g (Baumgarte, ω =
//! [`FloatingPlant::stabilization`]; the g term only on the gap): the terms vanish on the
//! constraint manifold, so they change no motion that satisfies the constraints, and they pull
//! the integrator's drift (~rtol) back to it. With M's Cholesky factor, z̈_free = M⁻¹(Q − h),
//! λ = (A M⁻¹ Aᵀ)⁻¹ (rhs − A z̈_free) and z̈ = z̈_free + M⁻¹ Aᵀ λ: the Gauss principle solved by
//! its multipliers, 5 + 4 unknowns instead of a basis per mode. Inactive rows get λ = 0
//! (their diagonal of A M⁻¹ Aᵀ set to 1).
//!
//! Q holds the same generalized forces as the edge model (eqs 2–5 on the angles: Bσu, −B Z(ż),
//! the sliding contacts' kinetic friction), so on the edge embedding J the edge model's eq (12)
//! is this system projected by Jᵀ: `tests/floating_edge.rs` checks that point by point and over
//! a closed-loop run.
//!
//! **Contact changes** are the edge model's (breakaway when |λ| reaches the static bound,
//! sticking as an inelastic impact, `crate::plant`'s docs), with the impact done in z: the
//! rates are projected M-orthogonally onto the new mode's constraint set, which on the edge is
//! the edge model's projection (Jᵀ M J = M(q)). The edge contact itself is held (bilateral):
//! its normal force and friction are reported ([`FbEvaluation::normal_force`],
//! [`FbEvaluation::edge_friction`]) for the check that it never pulls (λ₀ > 0) and how much
//! friction rolling needs; lift-off and slip at the edge are the next contact changes to add.

use nalgebra::{SMatrix, SVector};
use sb_model::Mode;
use sb_model::edge_contact::{EdgeContact, edge_contact, edge_coordinates};
use sb_model::floating_base::{FbCoords, fb_bias, fb_kinetic_energy, fb_mass_matrix, fb_potential_energy};
use sb_model::friction::{tread_friction_bound, tread_static_mu};
use sb_model::{Coords, Input, Params};

use crate::plant::Contacts;

/// Dimension of the floating plant's integrated state.
pub const FB_DIM: usize = 13;
/// The integrated state (z, ż, W_in, W_fric, W_emf).
pub type FbY = SVector<f64, FB_DIM>;

/// Split y into (z, ż).
#[must_use]
pub fn fb_split(y: &FbY) -> (FbCoords<f64>, FbCoords<f64>) {
    (y.fixed_rows::<5>(0).into_owned(), y.fixed_rows::<5>(5).into_owned())
}

/// y from (z, ż) with zero work integrals.
#[must_use]
pub fn fb_join(z: &FbCoords<f64>, zd: &FbCoords<f64>) -> FbY {
    let mut y = FbY::zeros();
    y.fixed_rows_mut::<5>(0).copy_from(z);
    y.fixed_rows_mut::<5>(5).copy_from(zd);
    y
}

/// Rows of the tread and chassis stiction constraints in z: φ̇ − α̇ and α̇ − θ̇.
const TREAD_ROW: [f64; 5] = [0.0, 0.0, -1.0, 1.0, 0.0];
const CHASSIS_ROW: [f64; 5] = [0.0, 0.0, 1.0, 0.0, -1.0];

/// One evaluation of the floating plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FbEvaluation {
    /// z̈.
    pub zdd: FbCoords<f64>,
    /// λ₀, the edge's normal force on the treads \[N\] (> 0 pushes them off the edge).
    pub normal_force: f64,
    /// λ₁, the edge's friction force along the run that keeps the treads rolling \[N\].
    pub edge_friction: f64,
    /// λ₂, the tread stiction torque (0 when sliding) \[N·m\].
    pub tread_force: f64,
    /// λ₃, the chassis stiction torque (0 when sliding) \[N·m\].
    pub chassis_force: f64,
    /// Power of the motors' Σu \[W\].
    pub input_power: f64,
    /// Friction dissipation (≥ 0) \[W\].
    pub friction_loss: f64,
    /// Back-EMF dissipation (≥ 0) \[W\].
    pub emf_loss: f64,
}

/// The floating-base plant on one edge: parameters, the edge's centre and the constraint
/// stabilization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloatingPlant {
    params: Params<f64>,
    /// Centre of the edge cylinder (x, y) \[m\]; (0, 0) is the edge model's frame.
    pub edge: (f64, f64),
    /// Baumgarte rate ω \[1/s\] (default [`FloatingPlant::DEFAULT_STABILIZATION`]).
    pub stabilization: f64,
}

impl FloatingPlant {
    /// ω = 20/s: well inside the 10 ms control period's bandwidth and far above the drift's
    /// time scale, so the constraint error stays at the integrator's tolerance.
    pub const DEFAULT_STABILIZATION: f64 = 20.0;

    /// A plant on the edge at the origin (the edge model's frame).
    #[must_use]
    pub fn new(params: Params<f64>) -> Self {
        Self { params, edge: (0.0, 0.0), stabilization: Self::DEFAULT_STABILIZATION }
    }

    /// Robot parameters.
    #[must_use]
    pub fn params(&self) -> &Params<f64> {
        &self.params
    }

    /// The edge contact at (z, ż).
    #[must_use]
    pub fn contact(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> EdgeContact<f64> {
        edge_contact(&self.params, self.edge, z, zd)
    }

    /// The edge model's (q, q̇) of a floating state on the edge.
    #[must_use]
    pub fn edge_state(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> (Coords<f64>, Coords<f64>) {
        edge_coordinates(&self.params, self.edge, z, zd)
    }

    /// The floating state of the edge model's (q, q̇) (the edge embedding, moved to the edge).
    #[must_use]
    pub fn floating_state(&self, q: &Coords<f64>, qd: &Coords<f64>) -> (FbCoords<f64>, FbCoords<f64>) {
        let (mut z, j, _) = sb_model::floating_base::edge_embedding(&self.params, q, qd);
        z[0] += self.edge.0;
        z[1] += self.edge.1;
        (z, j * qd)
    }

    /// Mechanical energy T + V \[J\] (V zero at the height of the edge model's edge centre).
    #[must_use]
    pub fn energy(&self, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> f64 {
        fb_kinetic_energy(&self.params, z, zd) + fb_potential_energy(&self.params, z)
    }

    /// Static (breakaway) bound of the treads \[N·m\] ([`crate::plant::Plant::tread_static_bound`]).
    #[must_use]
    pub fn tread_static_bound(&self, alpha: f64) -> f64 {
        tread_friction_bound(&self.params, alpha, tread_static_mu(&self.params))
    }

    /// Static bound of the chassis joint \[N·m\].
    #[must_use]
    pub fn chassis_static_bound(&self) -> f64 {
        sb_model::friction::chassis_static_bound(&self.params)
    }

    /// The active constraint rows of `mode` (edge rows always) and their right-hand sides
    /// A z̈ = rhs (module docs).
    fn rows(&self, mode: Mode, contact: &EdgeContact<f64>, zd: &FbCoords<f64>) -> ([bool; 4], SMatrix<f64, 4, 5>, SVector<f64, 4>) {
        let active = [true, true, mode.tread_stiction(), mode.chassis_stiction()];
        let mut a = SMatrix::<f64, 4, 5>::zeros();
        let rows = [contact.normal.into(), contact.tangent.into(), TREAD_ROW, CHASSIS_ROW];
        for (i, row) in rows.iter().enumerate() {
            if active[i] {
                for k in 0..5 {
                    a[(i, k)] = row[k];
                }
            }
        }
        let w = self.stabilization;
        let rate = a * zd;
        let rhs = SVector::<f64, 4>::new(
            -contact.normal_rate - 2.0 * w * rate[0] - w * w * contact.gap,
            -contact.tangent_rate - 2.0 * w * rate[1],
            if active[2] { -2.0 * w * rate[2] } else { 0.0 },
            if active[3] { -2.0 * w * rate[3] } else { 0.0 },
        );
        (active, a, rhs)
    }

    /// z̈, constraint forces and powers in contact state `c` with held command `u`. `None` only
    /// for a non-finite state (M or A M⁻¹ Aᵀ not positive definite).
    #[must_use]
    pub fn evaluate(&self, c: &Contacts, z: &FbCoords<f64>, zd: &FbCoords<f64>, u: &Input<f64>) -> Option<FbEvaluation> {
        let p = &self.params;
        let m = fb_mass_matrix(p, z);
        let h = fb_bias(p, z, zd);
        // Bσu and −B Z(ż) (eqs 4–5) on (α, φ, θ) = z[2], z[3], z[4], as the edge model's
        // B = [0 0; −1 0; 0 −1; 1 1] on (w, φ, α, θ).
        let (tau_s, tau_t) = (p.sigma_s() * u[0], p.sigma_t() * u[1]);
        let emf_s = -p.zeta_s() * (zd[4] - zd[3]);
        let emf_t = -p.zeta_t() * (zd[4] - zd[2]);
        let drive = FbCoords::new(0.0, 0.0, -tau_t, -tau_s, tau_s + tau_t);
        let emf = FbCoords::new(0.0, 0.0, -emf_t, -emf_s, emf_s + emf_t);
        let mut friction = FbCoords::zeros();
        if !c.mode.tread_stiction() {
            let f = tread_friction_bound(p, z[2], p.mu_k()) * c.tread_slip;
            friction[3] = -f;
            friction[2] = f;
        }
        if !c.mode.chassis_stiction() {
            let f = p.c_t() * c.chassis_slip;
            friction[2] -= f;
            friction[4] = f;
        }
        let chol = m.cholesky()?;
        let zdd_free = chol.solve(&(drive + emf + friction - h));
        let contact = self.contact(z, zd);
        let (active, a, rhs) = self.rows(c.mode, &contact, zd);
        let minv_at = chol.solve(&a.transpose());
        let mut s = a * minv_at;
        for (i, &on) in active.iter().enumerate() {
            if !on {
                s[(i, i)] = 1.0;
            }
        }
        let lambda = s.cholesky()?.solve(&(rhs - a * zdd_free));
        let zdd = zdd_free + minv_at * lambda;
        if !zdd.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(FbEvaluation {
            zdd,
            normal_force: lambda[0],
            edge_friction: lambda[1],
            tread_force: lambda[2],
            chassis_force: lambda[3],
            input_power: drive.dot(zd),
            friction_loss: -friction.dot(zd),
            emf_loss: -emf.dot(zd),
        })
    }

    /// Event functions of the two Coulomb contacts, as [`crate::plant::Plant::contact_events`]:
    /// [tread, chassis]; stuck: static bound − |λ|, sliding: s · relative rate.
    #[must_use]
    pub fn contact_events(&self, c: &Contacts, z: &FbCoords<f64>, zd: &FbCoords<f64>, u: &Input<f64>) -> [f64; 2] {
        let e = self.evaluate(c, z, zd, u);
        let (lt, lc) = e.map_or((0.0, 0.0), |e| (e.tread_force, e.chassis_force));
        let tread = if c.mode.tread_stiction() { self.tread_static_bound(z[2]) - lt.abs() } else { c.tread_slip * (zd[3] - zd[2]) };
        let chassis = if c.mode.chassis_stiction() { self.chassis_static_bound() - lc.abs() } else { c.chassis_slip * (zd[2] - zd[4]) };
        [tread, chassis]
    }

    /// The rates after sticking into `mode`: ż projected M-orthogonally onto the mode's
    /// constraint set (the edge rows included), ż − M⁻¹Aᵀ (A M⁻¹ Aᵀ)⁻¹ A ż. `None` for a
    /// non-finite state.
    #[must_use]
    pub fn impact(&self, mode: Mode, z: &FbCoords<f64>, zd: &FbCoords<f64>) -> Option<FbCoords<f64>> {
        let chol = fb_mass_matrix(&self.params, z).cholesky()?;
        let contact = self.contact(z, zd);
        let (active, a, _) = self.rows(mode, &contact, zd);
        let minv_at = chol.solve(&a.transpose());
        let mut s = a * minv_at;
        for (i, &on) in active.iter().enumerate() {
            if !on {
                s[(i, i)] = 1.0;
            }
        }
        let mu = s.cholesky()?.solve(&(a * zd));
        Some(zd - minv_at * mu)
    }

    /// Handles the crossing of contact event `index` (0 tread, 1 chassis) at state y, as
    /// [`crate::plant::Plant::transition`]: breakaway, or sticking with the inelastic impact
    /// (or, if the stuck contact could not hold, sliding the other way).
    #[must_use]
    pub fn transition(&self, c: &Contacts, index: usize, y: &FbY, u: &Input<f64>) -> (Contacts, FbY) {
        let (z, zd) = fb_split(y);
        let tread = index == 0;
        let stuck_now = if tread { c.mode.tread_stiction() } else { c.mode.chassis_stiction() };
        let mut next = *c;
        let mut y_next = *y;
        if stuck_now {
            let lambda = self.evaluate(c, &z, &zd, u).map_or(0.0, |e| if tread { e.tread_force } else { e.chassis_force });
            let slip = if lambda > 0.0 { -1.0 } else { 1.0 };
            if tread {
                next.tread_slip = slip;
                next.mode = Mode::from_stiction(false, c.mode.chassis_stiction());
            } else {
                next.chassis_slip = slip;
                next.mode = Mode::from_stiction(c.mode.tread_stiction(), false);
            }
            return (next, y_next);
        }
        let mode = if tread { Mode::from_stiction(true, c.mode.chassis_stiction()) } else { Mode::from_stiction(c.mode.tread_stiction(), true) };
        let Some(zd_after) = self.impact(mode, &z, &zd) else { return (next, y_next) };
        let candidate = Contacts { mode, ..*c };
        let holds = self.evaluate(&candidate, &z, &zd_after, u).is_some_and(|e| {
            if tread { e.tread_force.abs() <= self.tread_static_bound(z[2]) } else { e.chassis_force.abs() <= self.chassis_static_bound() }
        });
        if holds {
            next.mode = mode;
            next.impact_loss += (fb_kinetic_energy(&self.params, &z, &zd) - fb_kinetic_energy(&self.params, &z, &zd_after)).max(0.0);
            y_next.fixed_rows_mut::<5>(5).copy_from(&zd_after);
            if tread {
                next.tread_slip = 0.0;
            } else {
                next.chassis_slip = 0.0;
            }
        } else if tread {
            next.tread_slip = -c.tread_slip;
        } else {
            next.chassis_slip = -c.chassis_slip;
        }
        (next, y_next)
    }

    /// Makes the contacts consistent with the state and the (new) command before integrating,
    /// as [`crate::plant::Plant::settle`]. Returns the number of changes.
    pub fn settle(&self, c: &mut Contacts, y: &mut FbY, u: &Input<f64>) -> usize {
        let mut changes = 0;
        while changes < 4 {
            let (z, zd) = fb_split(y);
            let g = self.contact_events(c, &z, &zd, u);
            let stuck = [c.mode.tread_stiction(), c.mode.chassis_stiction()];
            let Some(i) = (0..2).find(|&i| stuck[i] && g[i] < 0.0) else { break };
            let (nc, ny) = self.transition(c, i, y, u);
            *c = nc;
            *y = ny;
            changes += 1;
        }
        changes
    }
}
