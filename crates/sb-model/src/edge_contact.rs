//! The treads' straight run on a step-edge cylinder, in floating-base coordinates (issue 16): the
//! contact's gap, its rolling (no-slip) condition, and their rows of the constraint Jacobian.
//!
//! Geometry (Fig. 2, tread thickness 0). The edge is a cylinder of radius ρ with centre `e`. The
//! tread assembly's axis runs from the sprocket axis p_S along d = (sin α, cos α); the straight
//! run that meets the edge lies at −r n from it, n = (−cos α, sin α) (ṅ = α̇ d, ḋ = −α̇ n). With
//! p = p_S − e:
//!
//! - **gap** g = n·p − (r + ρ) \[m\]: 0 in contact, > 0 apart;
//! - **contact position** w = −d·p \[m\]: where along the run the edge touches, the edge model's
//!   first coordinate (eq 1);
//! - **normal row** J_n = ∂g/∂z = (n_x, n_y, d·p, 0, 0), so ġ = J_n ż = n·ṗ − w α̇;
//! - **tangent row** J_t: the belt's material point at the contact moves at
//!   ṗ_S − r φ̇ d − w α̇ n (the assembly carries it, the sprocket drives the belt along d at
//!   −r(φ̇ − α̇) relative to it), so its slip along d is v_t = J_t ż = d·ṗ − r φ̇ with
//!   J_t = (d_x, d_y, 0, −r, 0);
//! - their **rate terms** J̇ ż, with which the contact's acceleration is J z̈ + J̇ ż:
//!   J̇_n ż = 2 α̇ d·ṗ − α̇² n·p, J̇_t ż = −α̇ n·ṗ.
//!
//! **The edge model is this contact held shut and rolling.** On the edge embedding
//! ([`crate::floating_base::edge_embedding`], e = 0) g = 0 and J_n J = 0 identically, and
//! J_t J q̇ = −(ẇ + r φ̇ − (r + ρ) α̇): the no-slip row a₁ of eq (9) with the opposite sign. So a
//! floating base with both rows imposed has the edge model's motion, and its tangential
//! multiplier is −λ₁. `crates/sb-model/tests/edge_contact.rs` checks the rows and rate terms
//! against finite differences and the embedding; `tools/derive_floating_base.py` derives them
//! from the geometry with sympy.

use crate::floating_base::FbCoords;
use crate::{Params, Real};

/// The contact's quantities at one state (module docs for the formulas).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeContact<T: Real> {
    /// Gap g = n·p − (r + ρ) \[m\].
    pub gap: T,
    /// Contact position along the run w = −d·p \[m\].
    pub w: T,
    /// Rate of the contact position ẇ = α̇ n·p − d·ṗ \[m/s\].
    pub w_rate: T,
    /// Normal row J_n \[-, -, m, -, -\].
    pub normal: FbCoords<T>,
    /// Tangent row J_t \[-, -, -, m, -\].
    pub tangent: FbCoords<T>,
    /// J̇_n ż \[m/s²\].
    pub normal_rate: T,
    /// J̇_t ż \[m/s²\].
    pub tangent_rate: T,
}

impl<T: Real> EdgeContact<T> {
    /// ġ = J_n ż \[m/s\].
    #[must_use]
    pub fn gap_rate(&self, zd: &FbCoords<T>) -> T {
        self.normal.dot(zd)
    }

    /// Slip rate of the belt on the edge v_t = J_t ż \[m/s\].
    #[must_use]
    pub fn slip_rate(&self, zd: &FbCoords<T>) -> T {
        self.tangent.dot(zd)
    }
}

/// The contact of the straight run with the edge cylinder centred at `edge` = (x, y) \[m\], at
/// state (z, ż) (module docs).
#[must_use]
pub fn edge_contact<T: Real>(p: &Params<T>, edge: (T, T), z: &FbCoords<T>, zd: &FbCoords<T>) -> EdgeContact<T> {
    let (sa, ca) = z[2].sin_cos();
    let (px, py) = (z[0] - edge.0, z[1] - edge.1);
    let (vx, vy, alpha_rate) = (zd[0], zd[1], zd[2]);
    // n = (−cos α, sin α), d = (sin α, cos α).
    let n_p = -ca * px + sa * py;
    let d_p = sa * px + ca * py;
    let n_v = -ca * vx + sa * vy;
    let d_v = sa * vx + ca * vy;
    let z0 = T::zero();
    EdgeContact {
        gap: n_p - p.r_rho(),
        w: -d_p,
        w_rate: alpha_rate * n_p - d_v,
        normal: FbCoords::new(-ca, sa, d_p, z0, z0),
        tangent: FbCoords::new(sa, ca, z0, -p.r(), z0),
        normal_rate: T::lit(2.0) * alpha_rate * d_v - alpha_rate * alpha_rate * n_p,
        tangent_rate: -alpha_rate * n_v,
    }
}

/// The edge model's coordinates (w, φ, α, θ) and rates from a floating-base state in contact
/// with the edge at `edge`: w from the contact position, the angles as they are.
#[must_use]
pub fn edge_coordinates<T: Real>(p: &Params<T>, edge: (T, T), z: &FbCoords<T>, zd: &FbCoords<T>) -> (crate::Coords<T>, crate::Coords<T>) {
    let c = edge_contact(p, edge, z, zd);
    (crate::Coords::new(c.w, z[3], z[2], z[4]), crate::Coords::new(c.w_rate, zd[3], zd[2], zd[4]))
}
