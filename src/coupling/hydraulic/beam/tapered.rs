//! Tapered leaf spring: rectangular section whose height varies linearly from h₁ at x = 0 to h₂
//! at x = L (thesis §6.2 asks for it; its Table A.2 has h₁ = 46 mm, h₂ = 17 mm), and its exact
//! static elastic (inertia-relief) flexibility.
//!
//! # Method
//!
//! EI(x) = E·W·h(x)³/12 and μ(x) = ρ·W·h(x) both vary. As for the uniform beam, the elastic
//! flexibility is the response to a unit load balanced by the d'Alembert load of the rigid-body
//! acceleration it causes, taken mass-orthogonal to the rigid modes 1 and x − x_c (x_c the
//! centre of mass):
//!
//! 1. Relief: q(z) = −μ(z)(α + β(z − x_c)), α = ΣF/m, β = Σ(F(ξ − x_c) + M)/J_c.
//! 2. Bending moment from the free end x = 0 (self-equilibrated, so it vanishes at x = L too):
//!    m(y) = F(y − ξ)₊ − M·H(y − ξ) + ∫₀^y (y − z) q(z) dz — a polynomial per piece, exact.
//! 3. w_p(x) = ∫₀ˣ (x − y) m(y)/EI(y) dy, θ_p(x) = ∫₀ˣ m/EI dy (w_p(0) = θ_p(0) = 0).
//! 4. Remove the rigid part: w = w_p − c₀ − c₁(x − x_c) with c₀ = ∫μ w_p/m and
//!    c₁ = ∫μ (x − x_c) w_p/J_c, each turned into one integral ∫ m/EI · (polynomial) dy by
//!    swapping the order of integration.
//!
//! The remaining integrands are polynomials over h(y)³, analytic except at the pole h = 0
//! outside [0, L]. They are integrated by 16-point Gauss–Legendre on panels split at every load
//! and output point (where m has a jump or kink) and bisected until each panel's half-width is
//! at most half its distance to the pole: the error is below ~1e-20 relative for any taper.
//! With h₁ = h₂ the result equals the closed form of [`FreeFreeBeam::flexibility`].
//!
//! Modes and residual flexibility of the tapered beam have no closed form and are not provided.
//!
//! # References
//!
//! * Thesis §6.2 (recommendation to include the varying cross-section), Table A.2.
//! * Karnopp, Margolis, Rosenberg, *System Dynamics*, §10 (static flexibility of a free body).

use faer::Mat;
use serde::{Deserialize, Serialize};

use super::error::BeamError;
use super::flexibility::{Dof, DofKind};
use super::{FreeFreeBeam, check_position, check_positive};

/// Gauss–Legendre order per panel.
const ORDER: usize = 16;

/// A free-free beam of rectangular section, width W constant, height linear from h₁ to h₂.
///
/// # Examples
///
/// ```
/// use torvib::coupling::hydraulic::beam::{Dof, TaperedBeam};
/// let spring = TaperedBeam { length: 0.372, height_start: 0.046, height_end: 0.017,
///                            width: 0.1, youngs_modulus: 200e9, density: 7850.0 };
/// let ends = Dof::end_dofs(spring.length);
/// let g = spring.flexibility(&ends, &ends).unwrap(); // 4×4 [m/N, rad/N; m/(N·m), rad/(N·m)]
/// let scale = (g[(0, 0)] * g[(2, 2)]).sqrt();
/// assert!((g[(0, 2)] - g[(2, 0)]).abs() < 1e-13 * scale); // reciprocity
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TaperedBeam {
    /// Length L \[m\].
    pub length: f64,
    /// Height h₁ at x = 0 \[m\].
    pub height_start: f64,
    /// Height h₂ at x = L \[m\].
    pub height_end: f64,
    /// Width W \[m\].
    pub width: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus: f64,
    /// Density ρ [kg/m³].
    pub density: f64,
}

impl TaperedBeam {
    /// Height h(x) = h₁ + (h₂ − h₁)x/L \[m\].
    pub fn height(&self, x: f64) -> f64 {
        self.height_start + (self.height_end - self.height_start) * x / self.length
    }

    /// Bending stiffness EI(x) = E·W·h(x)³/12 [N·m²].
    pub fn bending_stiffness(&self, x: f64) -> f64 {
        self.youngs_modulus * self.width * self.height(x).powi(3) / 12.0
    }

    /// Mass per length μ(x) = ρ·W·h(x) [kg/m].
    pub fn mass_per_length(&self, x: f64) -> f64 {
        self.density * self.width * self.height(x)
    }

    /// Mass ρ·W·L·(h₁ + h₂)/2 \[kg\].
    pub fn mass(&self) -> f64 {
        self.density * self.width * self.length * 0.5 * (self.height_start + self.height_end)
    }

    /// Centre of mass x_c = L(h₁ + 2h₂)/(3(h₁ + h₂)) \[m\].
    pub fn centre_of_mass(&self) -> f64 {
        let (h1, h2) = (self.height_start, self.height_end);
        self.length * (h1 + 2.0 * h2) / (3.0 * (h1 + h2))
    }

    /// Rotary inertia about the centre of mass ∫μ(x − x_c)² dx (no section rotary inertia)
    /// [kg·m²].
    pub fn rotary_inertia(&self) -> f64 {
        let xc = self.centre_of_mass();
        // cubic integrand: 3 points are exact
        gauss(0.0, self.length, 3, |x| self.mass_per_length(x) * (x - xc) * (x - xc))
    }

    /// The uniform beam of the mean height (the thesis' model, its eq A.2).
    pub fn mean_height_beam(&self) -> Result<FreeFreeBeam, BeamError> {
        self.check()?;
        let h = 0.5 * (self.height_start + self.height_end);
        FreeFreeBeam::new(
            self.length,
            self.youngs_modulus * self.width * h.powi(3) / 12.0,
            self.density * self.width * h,
        )
    }

    /// The exact static elastic flexibility between `outputs` and `loads` (see module docs).
    ///
    /// # Input
    ///
    /// * `outputs`, `loads` — as for [`FreeFreeBeam::flexibility`] (forces at `Deflection`,
    ///   moments at `Slope` dofs; θ = dw/dx, a moment does work on θ).
    ///
    /// # Output
    ///
    /// Matrix `outputs.len() × loads.len()` [m/N, rad/N, m/(N·m), rad/(N·m)]. Errors: an input
    /// that is not positive and finite (named), a position outside [0, L].
    pub fn flexibility(&self, outputs: &[Dof], loads: &[Dof]) -> Result<Mat<f64>, BeamError> {
        self.check()?;
        for d in outputs.iter().chain(loads) {
            check_position(d.position, self.length)?;
        }
        let frame = Frame::new(self);
        let mut g = Mat::<f64>::zeros(outputs.len(), loads.len());
        for (j, load) in loads.iter().enumerate() {
            let moment = BendingMoment::new(&frame, *load);
            let (c0, c1) = frame.rigid_part(&moment);
            for (i, out) in outputs.iter().enumerate() {
                let x = out.position;
                g[(i, j)] = match out.kind {
                    DofKind::Deflection => {
                        let wp = frame.integral(0.0, x, &moment, |y| x - y);
                        wp - c0 - c1 * (x - frame.xc)
                    }
                    DofKind::Slope => frame.integral(0.0, x, &moment, |_| 1.0) - c1,
                };
            }
        }
        Ok(g)
    }

    fn check(&self) -> Result<(), BeamError> {
        check_positive("length", self.length)?;
        check_positive("height_start", self.height_start)?;
        check_positive("height_end", self.height_end)?;
        check_positive("width", self.width)?;
        check_positive("youngs_modulus", self.youngs_modulus)?;
        check_positive("density", self.density)?;
        for (name, x) in [("bending stiffness at x = 0", 0.0), ("bending stiffness at x = L", self.length)] {
            check_positive(name, self.bending_stiffness(x))?;
        }
        Ok(())
    }
}

/// Mass properties and the pole of 1/EI, shared by all loads.
struct Frame<'a> {
    beam: &'a TaperedBeam,
    mass: f64,
    xc: f64,
    inertia: f64,
    /// Where h(x) = 0 (outside [0, L]); infinite for a uniform beam \[m\].
    pole: f64,
}

impl<'a> Frame<'a> {
    fn new(beam: &'a TaperedBeam) -> Self {
        let (h1, h2) = (beam.height_start, beam.height_end);
        let pole = if h1 == h2 { f64::INFINITY } else { beam.length * h1 / (h1 - h2) };
        Self { beam, mass: beam.mass(), xc: beam.centre_of_mass(), inertia: beam.rotary_inertia(), pole }
    }

    /// (c₀, c₁) of the rigid motion in w_p: c₀ = ∫μ w_p/m, c₁ = ∫μ(x − x_c) w_p/J, via
    /// ∫₀ᴸ μ(x) φ(x) w_p(x) dx = ∫₀ᴸ κ(y) ∫_y^L μ(x) φ(x)(x − y) dx dy.
    fn rigid_part(&self, moment: &BendingMoment) -> (f64, f64) {
        let (l, xc) = (self.beam.length, self.xc);
        let mu = |x: f64| self.beam.mass_per_length(x);
        // inner integrands are polynomials of degree ≤ 3: 3-point Gauss is exact
        let a = |y: f64| gauss(y, l, 3, |x| mu(x) * (x - y));
        let b = |y: f64| gauss(y, l, 3, |x| mu(x) * (x - xc) * (x - y));
        let c0 = self.integral(0.0, l, moment, a) / self.mass;
        let c1 = self.integral(0.0, l, moment, b) / self.inertia;
        (c0, c1)
    }

    /// ∫_a^b m(y)/EI(y) · weight(y) dy, split at the load point and graded towards the pole.
    fn integral(&self, a: f64, b: f64, moment: &BendingMoment, weight: impl Fn(f64) -> f64) -> f64 {
        let f = |y: f64| moment.at(y) / self.beam.bending_stiffness(y) * weight(y);
        let xi = moment.position;
        if a < xi && xi < b { self.graded(a, xi, &f) + self.graded(xi, b, &f) } else { self.graded(a, b, &f) }
    }

    /// Gauss–Legendre on [a, b], bisected until half-width ≤ half the distance to the pole.
    fn graded(&self, a: f64, b: f64, f: &impl Fn(f64) -> f64) -> f64 {
        if b <= a {
            return 0.0;
        }
        let half = 0.5 * (b - a);
        let distance = (self.pole - a).abs().min((self.pole - b).abs());
        if half <= 0.5 * distance || half < 1e-12 * self.beam.length {
            gauss(a, b, ORDER, f)
        } else {
            let mid = a + half;
            self.graded(a, mid, f) + self.graded(mid, b, f)
        }
    }
}

/// EI·w'' = m(y) for one unit load with its inertia relief: a piecewise polynomial.
struct BendingMoment {
    position: f64,
    kind: DofKind,
    /// −ρW·(a₀, a₁, a₂): the relief load is q(z) = −ρW(a₀ + a₁z + a₂z²).
    relief: [f64; 3],
}

impl BendingMoment {
    fn new(frame: &Frame, load: Dof) -> Self {
        let beam = frame.beam;
        let (xi, xc) = (load.position, frame.xc);
        // rigid accelerations caused by the unit load: α (translation), β (rotation about x_c)
        let (alpha, beta) = match load.kind {
            DofKind::Deflection => (1.0 / frame.mass, (xi - xc) / frame.inertia),
            DofKind::Slope => (0.0, 1.0 / frame.inertia),
        };
        // μ(z)(α + β(z − x_c)) = ρW (h₁ + k z)(α − βx_c + βz)
        let h1 = beam.height_start;
        let k = (beam.height_end - beam.height_start) / beam.length;
        let rw = beam.density * beam.width;
        let c = alpha - beta * xc;
        Self { position: xi, kind: load.kind, relief: [rw * h1 * c, rw * (h1 * beta + k * c), rw * k * beta] }
    }

    /// m(y): the load's own moment plus ∫₀^y (y − z) q(z) dz, using ∫₀^y (y − z) z^n dz =
    /// y^{n+2}/((n+1)(n+2)) [N·m per unit load].
    fn at(&self, y: f64) -> f64 {
        let [a0, a1, a2] = self.relief;
        let relief = -(a0 * y * y / 2.0 + a1 * y.powi(3) / 6.0 + a2 * y.powi(4) / 12.0);
        let own = match self.kind {
            DofKind::Deflection => (y - self.position).max(0.0),
            DofKind::Slope => {
                if y > self.position {
                    -1.0
                } else {
                    0.0
                }
            }
        };
        own + relief
    }
}

/// `order`-point Gauss–Legendre on [a, b].
fn gauss(a: f64, b: f64, order: usize, f: impl Fn(f64) -> f64) -> f64 {
    crate::la::quadrature::integrate(f, a, b, order)
}
