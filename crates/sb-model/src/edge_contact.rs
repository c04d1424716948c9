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
//!
//! **The whole belt** ([`belt_contact`], [`BeltPart`]). The run above is an infinite line: the
//! edge model's (eq 12 has no bound on w). The belt itself is the capsule around the segment from
//! p_S to the idler's axis p_F = p_S + ℓ d (ℓ = [`Params::tread_length`], 2 L_T for Table I),
//! radius r: the lower run (0 ≤ w ≤ ℓ, the
//! edge on the −n side; the contact above), the upper run (the same, on the +n side: u = +n, so
//! the gap, J_n and J̇_n ż change sign and J_t = (−d_x, −d_y, 0, −r, 0), J̇_t ż = +α̇ n·ṗ), and
//! the two end arcs wrapped on the sprockets (w > ℓ around p_F, w < 0 around p_S). On an arc
//! centred at c = p_S + s d (s = ℓ or 0), with D = |e − c|, u = (e − c)/D and t = (−u_y, u_x):
//!
//! - gap g = D − (r + ρ), J_n = −uᵀ J_c with J_c = ∂c/∂z = [1 0 s cos α 0 0; 0 1 −s sin α 0 0];
//! - the belt there is wrapped on the sprocket and moves with its rim, which turns at φ̇ (the
//!   idler has the drive sprocket's radius and belt), so the material point at c + r u moves at
//!   ċ + φ̇ r (u_y, −u_x) and its slip along t is v_t = t·ċ − r φ̇: J_t = tᵀ J_c − r e_φ;
//! - J̇_n ż = (t·ċ)²/D + s α̇² (u·d), J̇_t ż = (t·ċ)(u·ċ)/D − s α̇² (t·d) (from u̇ = −t (t·ċ)/D
//!   and J̇_c ż = −s α̇² d).
//!
//! At the run's ends (w = ℓ or 0, the edge on the −n side: u = −n, t = d) the arcs' gap, J_n and
//! J_t are the run's: the capsule's gap is C¹ and the rows continuous, so a contact passes from
//! the run onto an arc without an impact; only the rate terms jump (the arc's curvature 1/D
//! against the line's 0). A floating plant that holds the contact latches the part and makes its
//! end an event ([`BeltPart::boundary`]). `tools/derive_floating_base.py` derives every part
//! (sympy: each part's normal velocity of the belt point is ġ, the lower run is [`edge_contact`],
//! the rows are continuous at both ends); `crates/sb-model/tests/edge_contact.rs` compares.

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

/// The part of the belt's capsule that faces the edge ([`belt_contact`], module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BeltPart {
    /// The lower run between the sprockets (0 ≤ w ≤ ℓ, the edge on the −n side): the edge
    /// model's contact, [`edge_contact`].
    LowerRun,
    /// The upper run between the sprockets (the edge on the +n side).
    UpperRun,
    /// The arc wrapped on the idler (w > ℓ).
    Idler,
    /// The arc wrapped on the drive sprocket (w < 0).
    Drive,
}

impl BeltPart {
    /// The contact position w = −d·(p_S − e) \[m\] and the lower run's side n·(p_S − e) \[m\]
    /// (≥ 0 with the edge on the lower run's side) of the edge centred at `edge`.
    fn run_coordinates<T: Real>(edge: (T, T), z: &FbCoords<T>) -> (T, T) {
        let (sa, ca) = z[2].sin_cos();
        let (px, py) = (z[0] - edge.0, z[1] - edge.1);
        (-(sa * px + ca * py), -ca * px + sa * py)
    }

    /// The run on the edge's side.
    fn run_on_side<T: Real>(n_p: T) -> Self {
        if n_p >= T::zero() { Self::LowerRun } else { Self::UpperRun }
    }

    /// The part nearest the edge centred at `edge` with the robot at z: an arc beyond the
    /// run's ends, else the run on the edge's side.
    #[must_use]
    pub fn nearest<T: Real>(p: &Params<T>, edge: (T, T), z: &FbCoords<T>) -> Self {
        let (w, n_p) = Self::run_coordinates(edge, z);
        if w > p.tread_length() {
            Self::Idler
        } else if w < T::zero() {
            Self::Drive
        } else {
            Self::run_on_side(n_p)
        }
    }

    /// The part across this part's end, where a contact on it goes on when its
    /// [`BeltPart::end_distance`] crosses 0: from a run the arc at the end it reached (the
    /// idler's past w = ℓ/2, else the drive sprocket's), from an arc the run on the edge's side.
    #[must_use]
    pub fn across_end<T: Real>(self, p: &Params<T>, edge: (T, T), z: &FbCoords<T>) -> Self {
        let (w, n_p) = Self::run_coordinates(edge, z);
        match self {
            Self::LowerRun | Self::UpperRun if w > T::lit(0.5) * p.tread_length() => Self::Idler,
            Self::LowerRun | Self::UpperRun => Self::Drive,
            Self::Idler | Self::Drive => Self::run_on_side(n_p),
        }
    }

    /// How far the contact position w is inside this part's range \[m\]: min(w, ℓ − w) on a
    /// run, w − ℓ on the idler's arc, −w on the drive sprocket's. Positive while the part is
    /// the right one; its crossing of 0 is where the contact moves onto the next part.
    #[must_use]
    pub fn boundary<T: Real>(self, p: &Params<T>, w: T) -> T {
        let l = p.tread_length();
        match self {
            Self::LowerRun | Self::UpperRun => w.min(l - w),
            Self::Idler => w - l,
            Self::Drive => -w,
        }
    }

    /// [`BeltPart::boundary`] at the contact position of the edge centred at `edge` with the
    /// robot at z.
    #[must_use]
    pub fn end_distance<T: Real>(self, p: &Params<T>, edge: (T, T), z: &FbCoords<T>) -> T {
        self.boundary(p, Self::run_coordinates(edge, z).0)
    }

    /// Where along the assembly's axis an arc's sprocket centre is \[m\]: ℓ for the idler, 0
    /// for the drive sprocket; `None` on a run.
    #[must_use]
    pub fn arc_offset<T: Real>(self, p: &Params<T>) -> Option<T> {
        match self {
            Self::Idler => Some(p.tread_length()),
            Self::Drive => Some(T::zero()),
            Self::LowerRun | Self::UpperRun => None,
        }
    }
}

/// `part` of the belt against the edge cylinder centred at `edge` = (x, y) \[m\], at state
/// (z, ż) (module docs). For [`BeltPart::LowerRun`] it is [`edge_contact`]; w and ẇ are the
/// contact position along the run and its rate for every part (beyond the run's ends on the
/// arcs).
#[must_use]
pub fn belt_contact<T: Real>(p: &Params<T>, edge: (T, T), part: BeltPart, z: &FbCoords<T>, zd: &FbCoords<T>) -> EdgeContact<T> {
    let line = edge_contact(p, edge, z, zd);
    let s = match part {
        BeltPart::LowerRun => return line,
        BeltPart::UpperRun => {
            let (sa, ca) = z[2].sin_cos();
            let n_v = -ca * zd[0] + sa * zd[1];
            return EdgeContact {
                gap: -line.gap - T::lit(2.0) * p.r_rho(),
                normal: -line.normal,
                normal_rate: -line.normal_rate,
                tangent: FbCoords::new(-sa, -ca, T::zero(), -p.r(), T::zero()),
                tangent_rate: zd[2] * n_v,
                ..line
            };
        }
        BeltPart::Idler | BeltPart::Drive => part.arc_offset(p).unwrap_or_else(T::zero),
    };
    let (sa, ca) = z[2].sin_cos();
    let ad = zd[2];
    // The arc's centre c = p_S + s d and its velocity ċ = J_c ż.
    let (cx, cy) = (z[0] + s * sa, z[1] + s * ca);
    let (cvx, cvy) = (zd[0] + s * ca * ad, zd[1] - s * sa * ad);
    let (ex, ey) = (edge.0 - cx, edge.1 - cy);
    let dist = (ex * ex + ey * ey).sqrt();
    let (ux, uy) = (ex / dist, ey / dist);
    let (tx, ty) = (-uy, ux);
    let (t_c, u_c) = (tx * cvx + ty * cvy, ux * cvx + uy * cvy);
    let (u_d, t_d) = (ux * sa + uy * ca, tx * sa + ty * ca);
    let z0 = T::zero();
    EdgeContact {
        gap: dist - p.r_rho(),
        normal: FbCoords::new(-ux, -uy, -s * (ux * ca - uy * sa), z0, z0),
        tangent: FbCoords::new(tx, ty, s * (tx * ca - ty * sa), -p.r(), z0),
        normal_rate: t_c * t_c / dist + s * ad * ad * u_d,
        tangent_rate: t_c * u_c / dist - s * ad * ad * t_d,
        ..line
    }
}
