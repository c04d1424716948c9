//! Eq (12) in closed form for one contact mode: the simulator's right-hand side.
//!
//! [`crate::constraints::projected_dynamics`] is the reference: it builds the mode's basis S,
//! projects with a Cholesky factorization of SᵀMS and finds the constraint forces by a
//! least-squares solve with the constraint rows. It is written to be read next to the paper. This
//! module computes the same quantities with a fraction of the work, for the integrator that calls
//! it tens of thousands of times a run:
//!
//! - **one sine/cosine pair per angle**: [`MassAndBias`] evaluates M(q) (eq 1's kinetic energy)
//!   and the bias F(q, q̇) together from sin/cos of α and θ ([`crate::Real::sin_cos_model`]),
//!   with sin/cos(α − θ) from the angle-difference identities (the reference calls
//!   `sin_cos(α − θ)` twice, `sin_cos(α)` and `sin(θ)` once each, and friction's `sin(α)`
//!   again);
//! - **the mode's reduced system solved explicitly**: q̈ = S (SᵀMS)⁻¹ SᵀF (eq 12) with the
//!   k × k system (k = 3, 2, 2, 1 for NS, T, C, TC) solved by its adjugate, not by a general
//!   factorization; S has the unnormalised columns of [`crate::constraints::basis_columns`],
//!   and each mode's products by S's zeros and ones are written out of its formulas (the same
//!   bits as the projection with S as data, which the unit tests keep as the check);
//! - **constraint forces by dual vectors**: with ρ = M q̈ − F = Aᵀλ (eq 8, A the active rows of
//!   eqs 9–11), λᵢ = vᵢᵀρ for any vᵢ with A vᵢ = eᵢ. The vectors v₁ = (1, 0, 0, 0) (no-slip),
//!   v₂ = (−r, 1, 0, 0) (treads) and v₃ = (ρ, 1, 1, 0) (chassis) satisfy that in every mode in
//!   which their row is active (a₁ = (1, r, −(r + ρ), 0), a₂ = (0, 1, −1, 0),
//!   a₃ = (0, 0, 1, −1)), so each force costs a dot product instead of a Gram solve.
//!
//! The two agree to rounding (`tests/mode_dynamics.rs`: relative 1e-12 over random states in
//! every mode); the reference stays the definition.

use nalgebra::Matrix4;

use crate::constraints::Mode;
use crate::{Coords, Params, Real};

/// The distinct entries of the symmetric mass matrix M(q) (eq 1); m₁₂ = m₂₃ = 0 always.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymMass<T: Real> {
    /// m₁₁ = m \[kg\].
    pub m11: T,
    /// m₁₃ = −(r + ρ) m \[kg·m\].
    pub m13: T,
    /// m₁₄ = −m_c l_c sin(α − θ) \[kg·m\].
    pub m14: T,
    /// m₂₂ = J_s + J_sm \[kg·m²\].
    pub m22: T,
    /// m₂₄ = −J_sm \[kg·m²\].
    pub m24: T,
    /// m₃₃ \[kg·m²\].
    pub m33: T,
    /// m₃₄ \[kg·m²\].
    pub m34: T,
    /// m₄₄ \[kg·m²\].
    pub m44: T,
}

impl<T: Real> SymMass<T> {
    /// M(q) from the tread position w and sin/cos(α − θ) (`sd`, `cd`): the only ways q enters it.
    #[inline]
    #[must_use]
    pub fn with(k: &ModelConstants<T>, w: T, sd: T, cd: T) -> Self {
        let (m, big_r, a) = (k.m, k.big_r, k.a);
        Self {
            m11: m,
            m13: -big_r * m,
            m14: -a * sd,
            m22: k.m22,
            m24: k.m24,
            // J_T + J_TM + m_T l_T (l_T − 2w) + m (R² + w²)
            m33: k.m33_0 + w * (m * w - T::lit(2.0) * k.mt_lt),
            m34: a * (big_r * sd - w * cd) - k.j_tm,
            m44: k.m44,
        }
    }

    /// M s.
    #[inline]
    #[must_use]
    pub fn mul(&self, s: &[T; 4]) -> [T; 4] {
        [
            self.m11 * s[0] + self.m13 * s[2] + self.m14 * s[3],
            self.m22 * s[1] + self.m24 * s[3],
            self.m13 * s[0] + self.m33 * s[2] + self.m34 * s[3],
            self.m14 * s[0] + self.m24 * s[1] + self.m34 * s[2] + self.m44 * s[3],
        ]
    }

    /// The full 4 × 4 matrix.
    #[must_use]
    pub fn matrix(&self) -> Matrix4<T> {
        let z = T::zero();
        Matrix4::new(
            self.m11, z, self.m13, self.m14, //
            z, self.m22, z, self.m24, //
            self.m13, z, self.m33, self.m34, //
            self.m14, self.m24, self.m34, self.m44,
        )
    }
}


/// Mechanical energy T + V \[J\] the fast way, for a simulator that reads it at every control
/// instant: T = ½ q̇ᵀ M(q) q̇ with M from [`SymMass::with`] and
/// V = g [m (R sin α − w cos α) + m_T l_T cos α + m_C l_C cos θ] (R = r + ρ), one
/// [`Real::sin_cos_model`] per angle. Equal to [`crate::kinetic_energy`] and
/// [`crate::potential_energy`] summed (built from the body velocities and positions instead) to
/// rounding (`tests/mode_dynamics.rs`).
#[must_use]
#[inline]
pub fn mechanical_energy<T: Real>(k: &ModelConstants<T>, q: &Coords<T>, qd: &Coords<T>) -> T {
    let (sa, ca) = q[2].sin_cos_model();
    let (st, ct) = q[3].sin_cos_model();
    mechanical_energy_trig(k, q, qd, [sa, ca, st, ct])
}

/// [`mechanical_energy`] from [sin α, cos α, sin θ, cos θ] already known.
#[must_use]
#[inline]
pub fn mechanical_energy_trig<T: Real>(k: &ModelConstants<T>, q: &Coords<T>, qd: &Coords<T>, trig: [T; 4]) -> T {
    let w = q[0];
    let [sa, ca, st, ct] = trig;
    let mass = SymMass::with(k, w, sa * ct - ca * st, ca * ct + sa * st);
    let v = [qd[0], qd[1], qd[2], qd[3]];
    let mv = mass.mul(&v);
    let kinetic = T::lit(0.5) * dot(&v, &mv);
    let potential = k.g * (k.m * (k.big_r * sa - w * ca) + k.mt_lt * ca + k.a * ct);
    kinetic + potential
}

/// M(q) and F(q, q̇) of one configuration, with the sines and cosines they were built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassAndBias<T: Real> {
    /// Mass matrix M(q) (eq 1), its distinct entries.
    pub m: SymMass<T>,
    /// Bias F(q, q̇): Coriolis, centrifugal and gravity terms, as [`crate::bias_vector()`] \[N, N·m\].
    pub bias: [T; 4],
    /// sin α.
    pub sin_alpha: T,
    /// cos α.
    pub cos_alpha: T,
}

/// The parameter combinations M(q) and F(q, q̇) use, computed once per robot (eq 1's
/// coefficients; see [`crate::mass_matrix()`] and [`crate::bias_vector()`] for the terms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelConstants<T: Real> {
    /// m = m_S + m_T + m_C \[kg\].
    pub m: T,
    /// g \[m/s²\].
    pub g: T,
    /// R = r + ρ \[m\].
    pub big_r: T,
    /// m_C l_C \[kg·m\].
    pub a: T,
    /// m_T l_T \[kg·m\].
    pub mt_lt: T,
    /// m₂₂ = J_S + J_SM \[kg·m²\].
    pub m22: T,
    /// m₂₄ = −J_SM \[kg·m²\].
    pub m24: T,
    /// m₃₃ at w = 0: J_T + J_TM + m_T l_T² + m R² \[kg·m²\].
    pub m33_0: T,
    /// m₄₄ = m_C l_C² + J_C + J_SM + J_TM \[kg·m²\].
    pub m44: T,
    /// J_TM \[kg·m²\].
    pub j_tm: T,
}

impl<T: Real> ModelConstants<T> {
    /// The combinations for parameters `p`.
    #[must_use]
    pub fn new(p: &Params<T>) -> Self {
        let m = p.m();
        let big_r = p.r_rho();
        Self {
            m,
            g: p.g(),
            big_r,
            a: p.m_c() * p.l_c(),
            mt_lt: p.m_t() * p.l_t(),
            m22: p.j_s() + p.j_sm(),
            m24: -p.j_sm(),
            m33_0: p.j_t() + p.j_tm() + p.m_t() * p.l_t() * p.l_t() + m * big_r * big_r,
            m44: p.m_c() * p.l_c() * p.l_c() + p.j_c() + p.j_sm() + p.j_tm(),
            j_tm: p.j_tm(),
        }
    }
}

impl<T: Real> MassAndBias<T> {
    /// M(q) and F(q, q̇) from one `sin_cos_model` of α and one of θ (equal to [`crate::mass_matrix()`]
    /// and [`crate::bias_vector()`] to rounding).
    #[must_use]
    #[inline]
    pub fn new(p: &Params<T>, q: &Coords<T>, qd: &Coords<T>) -> Self {
        Self::with(&ModelConstants::new(p), q, qd)
    }

    /// [`MassAndBias::new`] with the parameter combinations already computed.
    #[must_use]
    #[inline]
    pub fn with(k: &ModelConstants<T>, q: &Coords<T>, qd: &Coords<T>) -> Self {
        let (sa, ca) = q[2].sin_cos_model();
        let (st, ct) = q[3].sin_cos_model();
        Self::with_trig(k, q, qd, [sa, ca, st, ct])
    }

    /// [`MassAndBias::with`] from [sin α, cos α, sin θ, cos θ] already known (the simulator
    /// gets them from a nearby point, [`crate::trig::sin_cos_near`]).
    #[must_use]
    #[inline]
    pub fn with_trig(k: &ModelConstants<T>, q: &Coords<T>, qd: &Coords<T>, trig: [T; 4]) -> Self {
        let w = q[0];
        let (wd, alphad, thetad) = (qd[0], qd[2], qd[3]);
        let [sa, ca, st, ct] = trig;
        // sin/cos(α − θ)
        let sd = sa * ct - ca * st;
        let cd = ca * ct + sa * st;
        let (m, g, big_r, a) = (k.m, k.g, k.big_r, k.a);
        let two = T::lit(2.0);
        let zero = T::zero();

        let mass = SymMass::with(k, w, sd, cd);

        let tread_moment = k.mt_lt - m * w;
        let td2 = thetad * thetad;
        let ad2 = alphad * alphad;
        let mg = m * g;
        let f1 = tread_moment * ad2 + a * td2 * cd - mg * ca;
        let f3 = -two * tread_moment * wd * alphad - a * td2 * (big_r * cd + w * sd) + mg * big_r * ca - g * tread_moment * sa;
        let f4 = a * (big_r * ad2 * cd - two * alphad * wd * cd + ad2 * w * sd - g * st);
        Self { m: mass, bias: [f1, zero, f3, f4], sin_alpha: sa, cos_alpha: ca }
    }
}

/// q̈ and the constraint forces of eq (12) in one mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeDynamics<T: Real> {
    /// q̈ = S (SᵀMS)⁻¹ SᵀF.
    pub qdd: [T; 4],
    /// λ₁, no-slip (eq 9) \[N\].
    pub no_slip_force: T,
    /// λ₂, tread stiction (eq 10) \[N·m\]; 0 when the treads slide.
    pub tread_force: T,
    /// λ₃, chassis stiction (eq 11) \[N·m\]; 0 when the chassis joint slides.
    pub chassis_force: T,
}

/// Eq (12) in `mode` for mass matrix `m` and generalized force `force` (applied minus bias, as
/// [`crate::constraints::projected_dynamics_from`] takes it). With `forces = false` the constraint
/// forces are left at 0 (the integrator's right-hand side needs only q̈). `None` when SᵀMS is
/// not positive definite (only for non-finite input).
#[must_use]
#[inline]
pub fn mode_dynamics<T: Real>(p: &Params<T>, mode: Mode, m: &SymMass<T>, force: &[T; 4], forces: bool) -> Option<ModeDynamics<T>> {
    let (z, r, rho) = (T::zero(), p.r(), p.rho());
    let qdd = match mode {
        Mode::NoSlip => no_slip(m, force, -r, r + rho)?,
        Mode::Tread => tread(m, force, rho)?,
        Mode::Chassis => chassis(m, force, -r, r + rho)?,
        Mode::TreadChassis => tread_chassis(m, force, rho)?,
    };
    if !forces {
        return Some(ModeDynamics { qdd, no_slip_force: z, tread_force: z, chassis_force: z });
    }
    let mq = m.mul(&qdd);
    let res = [mq[0] - force[0], mq[1] - force[1], mq[2] - force[2]];
    let tread_force = if mode.tread_stiction() { res[1] - r * res[0] } else { z };
    let chassis_force = if mode.chassis_stiction() { rho * res[0] + res[1] + res[2] } else { z };
    Some(ModeDynamics { qdd, no_slip_force: res[0], tread_force, chassis_force })
}

#[inline]
fn dot<T: Real>(a: &[T; 4], b: &[T; 4]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

#[inline]
fn positive<T: Real>(d: T) -> Option<T> {
    (d > T::zero() && d.is_finite()).then_some(d)
}

// The modes' projections, eq (12) with S = the unnormalised columns of
// crate::constraints::basis_columns: spin (−r, 1, 0, 0), roll (R, 0, 1, 0), chassis (0, 0, 0, 1),
// together (ρ, 1, 1, 0), in C the roll with the chassis (R, 0, 1, 1), in TC (ρ, 1, 1, 1); R = r + ρ.
// Each is the generic k × k projection (`tests::project1/2/3`, which takes S as data) with the
// products by S's zeros and ones written out of it: the same operations on the other terms in the
// same order, so the same bits for a finite non-zero result (only the sign of an exactly zero one
// can differ; x·0 and x + 0 are not free in IEEE arithmetic, and the compiler may not drop them:
// 9.76 M -> 8.86 M instructions an ideal-sensor balance run, 15.60 M -> 14.64 M with the modelled
// sensors, issue 13). Tested bit for bit against the generic form in every mode. (In NS, M·roll's
// first row m₁₁R + m₁₃ is exactly 0, spin and roll being M-orthogonal: `a01` is then −0 where the
// generic sum gives +0, which no later operation can tell apart.)

/// NS: S = [spin, roll, chassis], k = 3 (`nr` = −r, `rr` = R).
#[inline]
fn no_slip<T: Real>(m: &SymMass<T>, f: &[T; 4], nr: T, rr: T) -> Option<[T; 4]> {
    // The rows of M·spin and M·roll that S picks (M·roll's row 1 is 0), M·chassis = M's last
    // column.
    let ms0 = [m.m11 * nr, m.m22];
    let ms1 = [m.m11 * rr + m.m13, m.m13 * rr + m.m33];
    let (a00, a01, a02) = (nr * ms0[0] + ms0[1], nr * ms1[0], nr * m.m14 + m.m24);
    let (a11, a12, a22) = (rr * ms1[0] + ms1[1], rr * m.m14 + m.m34, m.m44);
    let b = [nr * f[0] + f[1], rr * f[0] + f[2], f[3]];
    let v = solve3_sym([a00, a01, a02, a11, a12, a22], &b)?;
    Some([nr * v[0] + rr * v[1], v[0], v[1], v[2]])
}

/// T: S = [together, chassis], k = 2.
#[inline]
fn tread<T: Real>(m: &SymMass<T>, f: &[T; 4], rho: T) -> Option<[T; 4]> {
    let ms0 = [m.m11 * rho + m.m13, m.m22, m.m13 * rho + m.m33];
    let a00 = positive(rho * ms0[0] + ms0[1] + ms0[2])?;
    let a01 = rho * m.m14 + m.m24 + m.m34;
    let a11 = m.m44;
    let (b0, b1) = (rho * f[0] + f[1] + f[2], f[3]);
    let det = positive(a00 * a11 - a01 * a01)?;
    let (v0, v1) = ((a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det);
    Some([rho * v0, v0, v0, v1])
}

/// C: S = [spin, (R, 0, 1, 1)], k = 2 (`nr` = −r, `rr` = R).
#[inline]
fn chassis<T: Real>(m: &SymMass<T>, f: &[T; 4], nr: T, rr: T) -> Option<[T; 4]> {
    let ms1 = [m.m11 * rr + m.m13 + m.m14, m.m24, m.m13 * rr + m.m33 + m.m34, m.m14 * rr + m.m34 + m.m44];
    let ms0 = [m.m11 * nr, m.m22];
    let a00 = positive(nr * ms0[0] + ms0[1])?;
    let a01 = nr * ms1[0] + ms1[1];
    let a11 = rr * ms1[0] + ms1[2] + ms1[3];
    let (b0, b1) = (nr * f[0] + f[1], rr * f[0] + f[2] + f[3]);
    let det = positive(a00 * a11 - a01 * a01)?;
    let (v0, v1) = ((a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det);
    Some([nr * v0 + rr * v1, v0, v1, v1])
}

/// TC: S = (ρ, 1, 1, 1), k = 1.
#[inline]
fn tread_chassis<T: Real>(m: &SymMass<T>, f: &[T; 4], rho: T) -> Option<[T; 4]> {
    let ms = [m.m11 * rho + m.m13 + m.m14, m.m22 + m.m24, m.m13 * rho + m.m33 + m.m34, m.m14 * rho + m.m24 + m.m34 + m.m44];
    let a = positive(rho * ms[0] + ms[1] + ms[2] + ms[3])?;
    let v = (rho * f[0] + f[1] + f[2] + f[3]) / a;
    Some([rho * v, v, v, v])
}

/// The symmetric positive definite 3 × 3 system [a00 a01 a02; · a11 a12; · · a22] v = b by its
/// adjugate; Sylvester's criterion for positive definiteness (`None` when it fails).
#[inline]
fn solve3_sym<T: Real>(a: [T; 6], b: &[T; 3]) -> Option<[T; 3]> {
    let [a00, a01, a02, a11, a12, a22] = a;
    let c00 = a11 * a22 - a12 * a12;
    let c01 = a02 * a12 - a01 * a22;
    let c02 = a01 * a12 - a02 * a11;
    let c11 = a00 * a22 - a02 * a02;
    let c12 = a01 * a02 - a00 * a12;
    let c22 = a00 * a11 - a01 * a01;
    positive(a00)?;
    positive(c22)?;
    let det = positive(a00 * c00 + a01 * c01 + a02 * c02)?;
    Some([
        (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det,
        (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det,
        (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn combine<T: Real, const K: usize>(s: &[[T; 4]; K], v: &[T; K]) -> [T; 4] {
        let mut out = [T::zero(); 4];
        for (col, &vj) in s.iter().zip(v) {
            for i in 0..4 {
                out[i] += col[i] * vj;
            }
        }
        out
    }

    fn project1<T: Real>(m: &SymMass<T>, f: &[T; 4], s: &[T; 4]) -> Option<[T; 4]> {
        let a = positive(dot(s, &m.mul(s)))?;
        Some(combine(&[*s], &[dot(s, f) / a]))
    }

    fn project2<T: Real>(m: &SymMass<T>, f: &[T; 4], s: &[[T; 4]; 2]) -> Option<[T; 4]> {
        let ms1 = m.mul(&s[1]);
        let a00 = positive(dot(&s[0], &m.mul(&s[0])))?;
        let a01 = dot(&s[0], &ms1);
        let a11 = dot(&s[1], &ms1);
        let (b0, b1) = (dot(&s[0], f), dot(&s[1], f));
        let det = positive(a00 * a11 - a01 * a01)?;
        Some(combine(s, &[(a11 * b0 - a01 * b1) / det, (a00 * b1 - a01 * b0) / det]))
    }

    fn project3<T: Real>(m: &SymMass<T>, f: &[T; 4], s: &[[T; 4]; 3]) -> Option<[T; 4]> {
        let ms = [m.mul(&s[0]), m.mul(&s[1]), m.mul(&s[2])];
        let (a00, a01, a02) = (dot(&s[0], &ms[0]), dot(&s[0], &ms[1]), dot(&s[0], &ms[2]));
        let (a11, a12, a22) = (dot(&s[1], &ms[1]), dot(&s[1], &ms[2]), dot(&s[2], &ms[2]));
        let b = [dot(&s[0], f), dot(&s[1], f), dot(&s[2], f)];
        // The 3 × 3 solve is shared (its adjugate is checked against the reference projection in
        // tests/mode_dynamics.rs); what this form checks is the projection around it.
        let v = solve3_sym([a00, a01, a02, a11, a12, a22], &b)?;
        Some(combine(s, &v))
    }

    /// The generic projections, S as data: what the modes' written-out forms must equal.
    fn generic<T: Real>(p: &Params<T>, mode: Mode, m: &SymMass<T>, f: &[T; 4]) -> Option<[T; 4]> {
        let (o, z, r, rho) = (T::one(), T::zero(), p.r(), p.rho());
        let rr = r + rho;
        let (spin, roll, chassis, together) = ([-r, o, z, z], [rr, z, o, z], [z, z, z, o], [rho, o, o, z]);
        match mode {
            Mode::NoSlip => project3(m, f, &[spin, roll, chassis]),
            Mode::Tread => project2(m, f, &[together, chassis]),
            Mode::Chassis => project2(m, f, &[spin, [rr, z, o, o]]),
            Mode::TreadChassis => project1(m, f, &[rho, o, o, o]),
        }
    }

    /// A deterministic spread of values in [lo, hi) (a Weyl sequence: no RNG dependency).
    fn spread(i: u64, k: u64, lo: f64, hi: f64) -> f64 {
        let x = (i.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(k.wrapping_mul(0xBF58_476D_1CE4_E5B9)) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * x
    }

    #[test]
    fn written_out_projections_are_the_generic_ones_bit_for_bit() {
        let p = Params::<f64>::switchblade();
        let k = ModelConstants::new(&p);
        let mut compared = 0;
        for i in 0..20_000u64 {
            let q = Coords::new(spread(i, 1, -0.05, 0.3), spread(i, 2, -20.0, 20.0), spread(i, 3, 0.2, 2.9), spread(i, 4, -1.0, 4.0));
            let qd = Coords::new(spread(i, 5, -1.0, 1.0), spread(i, 6, -30.0, 30.0), spread(i, 7, -5.0, 5.0), spread(i, 8, -5.0, 5.0));
            let f = [spread(i, 9, -20.0, 20.0), spread(i, 10, -2.0, 2.0), spread(i, 11, -5.0, 5.0), spread(i, 12, -5.0, 5.0)];
            let mb = MassAndBias::with(&k, &q, &qd);
            for mode in Mode::ALL {
                let fast = mode_dynamics(&p, mode, &mb.m, &f, false).map(|d| d.qdd);
                let want = generic(&p, mode, &mb.m, &f);
                let (fast, want) = (fast.unwrap(), want.unwrap());
                for j in 0..4 {
                    assert_eq!(fast[j].to_bits(), want[j].to_bits(), "{} q̈[{j}] at sample {i}: {} vs {}", mode.name(), fast[j], want[j]);
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 80_000);
        // A matrix that is not positive definite is refused by both.
        let mut bad = MassAndBias::with(&k, &Coords::zeros(), &Coords::zeros()).m;
        bad.m44 = -1.0;
        for mode in [Mode::NoSlip, Mode::Tread, Mode::Chassis] {
            assert!(mode_dynamics(&p, mode, &bad, &[1.0; 4], false).is_none(), "{}", mode.name());
            assert!(generic(&p, mode, &bad, &[1.0; 4]).is_none(), "{}", mode.name());
        }
    }
}
