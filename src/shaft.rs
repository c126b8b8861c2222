//! Uniform distributed shafts in torsion: exact free-free modes plus the exact residual compliance.
//!
//! A uniform shaft of length L, polar second moment J_p, shear modulus G and density ρ obeys
//! G·J_p·∂²θ/∂x² = ρ·J_p·∂²θ/∂t². Its free-free modes are Y_n(x) = cos(nπx/L), n = 0, 1, 2, … with
//! ω_n = (nπ/L)·√(G/ρ). With ∫₀ᴸ ρJ_p Y_n² dx as modal inertia:
//! - m_0 = ρJ_pL (the rigid-body mode), m_n = ρJ_pL/2 for n ≥ 1;
//! - k_n = m_n·ω_n² = G·J_p·n²π²/(2L).
//!
//! The exact elastic (inertia-relief) end flexibility is the closed form of Σ_{n≥1} Y_n Y_nᵀ/k_n at the ends,
//! using Σ 1/n² = π²/6 and Σ (−1)ⁿ/n² = −π²/12:
//!
//! ```text
//! G_ends = L/(6·G·J_p) · [[ 2, −1],
//!                         [−1,  2]]
//! ```
//!
//! so that N retained modes plus the residual R = G_ends − Σ_{n≤N} Y_n Y_nᵀ/k_n reproduce the static twist
//! T·L/(G·J_p) of a shaft held at one end exactly, and the first N natural frequencies exactly.
//! Reference: Karnopp, Margolis & Rosenberg, *System Dynamics*, 5th ed., ch. 10 (modal models with residual
//! compliance); thesis §3.2.4 (which sums the residual as a truncated series; here it is exact).

use crate::assembly::{Output, OutputKind, TorqueLaw};
use crate::element::{Combination, Element, Stamp};
use std::f64::consts::PI;

/// A uniform circular shaft, solid or hollow.
#[derive(Debug, Clone, PartialEq)]
pub struct UniformShaft {
    /// Length \[m\].
    pub length: f64,
    /// Outer diameter \[m\].
    pub outer_diameter: f64,
    /// Inner diameter (0 for solid) \[m\].
    pub inner_diameter: f64,
    /// Shear modulus \[Pa\].
    pub shear_modulus: f64,
    /// Density [kg/m³].
    pub density: f64,
    /// Retained flexible modes [-].
    pub modes: usize,
    /// Modal damping ratio of the retained flexible modes [-].
    pub damping_ratio: f64,
}

impl UniformShaft {
    /// Polar second moment of area J_p = π(D⁴ − d⁴)/32 \[m⁴\].
    pub fn polar_moment(&self) -> f64 {
        PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 32.0
    }

    /// Torsional rigidity G·J_p [N·m²].
    pub fn torsional_rigidity(&self) -> f64 {
        self.shear_modulus * self.polar_moment()
    }

    /// Static end-to-end stiffness G·J_p/L [N·m/rad].
    pub fn static_stiffness(&self) -> f64 {
        self.torsional_rigidity() / self.length
    }

    /// Total polar mass moment of inertia ρ·J_p·L [kg·m²].
    pub fn polar_inertia(&self) -> f64 {
        self.density * self.polar_moment() * self.length
    }

    /// Torsional wave speed √(G/ρ) [m/s].
    pub fn wave_speed(&self) -> f64 {
        (self.shear_modulus / self.density).sqrt()
    }

    /// Free-free natural frequency of mode n (n = 0 is the rigid-body mode) [rad/s].
    pub fn natural_frequency(&self, n: usize) -> f64 {
        n as f64 * PI / self.length * self.wave_speed()
    }

    /// Modal inertia of mode n with Y_n = cos(nπx/L) [kg·m²].
    pub fn modal_inertia(&self, n: usize) -> f64 {
        if n == 0 { self.polar_inertia() } else { 0.5 * self.polar_inertia() }
    }

    /// Modal stiffness k_n = G·J_p·n²π²/(2L) [N·m/rad].
    pub fn modal_stiffness(&self, n: usize) -> f64 {
        let nf = n as f64;
        self.torsional_rigidity() * nf * nf * PI * PI / (2.0 * self.length)
    }

    /// Modal damping 2ζω_n m_n of mode n ≥ 1 [N·m·s/rad]; the rigid-body mode has none.
    pub fn modal_damping(&self, n: usize) -> f64 {
        if n == 0 { 0.0 } else { 2.0 * self.damping_ratio * self.natural_frequency(n) * self.modal_inertia(n) }
    }

    /// Mode shape Y_n at the two ends, [Y_n(0), Y_n(L)] = [1, (−1)ⁿ] [-].
    pub fn end_shape(n: usize) -> [f64; 2] {
        [1.0, if n.is_multiple_of(2) { 1.0 } else { -1.0 }]
    }

    /// Mode shape Y_n(x) = cos(nπx/L) [-].
    pub fn shape(&self, n: usize, x: f64) -> f64 {
        (n as f64 * PI * x / self.length).cos()
    }

    /// Exact elastic end flexibility (all flexible modes) [rad/(N·m)].
    pub fn end_flexibility(&self) -> [[f64; 2]; 2] {
        let c = self.length / (6.0 * self.torsional_rigidity());
        [[2.0 * c, -c], [-c, 2.0 * c]]
    }

    /// Exact residual end flexibility of the modes above `retained` [rad/(N·m)].
    ///
    /// The tail sums Σ_{n>N} 1/n² and Σ_{n>N} (−1)ⁿ/n² are formed as closed form minus the retained
    /// terms, which is exact to rounding for any practical N.
    pub fn residual_end_flexibility(&self, retained: usize) -> [[f64; 2]; 2] {
        let mut same = PI * PI / 6.0;
        let mut alt = -PI * PI / 12.0;
        for n in 1..=retained {
            let inv = 1.0 / (n as f64 * n as f64);
            same -= inv;
            alt -= if n.is_multiple_of(2) { inv } else { -inv };
        }
        let c = 2.0 * self.length / (self.torsional_rigidity() * PI * PI);
        [[c * same, c * alt], [c * alt, c * same]]
    }
}

impl UniformShaft {
    /// The residual end stiffness K_r, the inverse of [`Self::residual_end_flexibility`] with the retained
    /// modes [N·m/rad].
    pub fn residual_end_stiffness(&self) -> [[f64; 2]; 2] {
        let r = self.residual_end_flexibility(self.modes);
        let det = r[0][0] * r[1][1] - r[0][1] * r[1][0];
        [[r[1][1] / det, -r[0][1] / det], [-r[1][0] / det, r[0][0] / det]]
    }

    /// The end twists left to the residual compliance, d = θ_ends − Φη, of local coordinates
    /// u = [θ_from, θ_to, η_0 … η_N] \[rad\].
    fn residual_twists(&self, u: &[f64]) -> [f64; 2] {
        let mut d = [u[0], u[1]];
        for (end, dd) in d.iter_mut().enumerate() {
            for mode in 0..=self.modes {
                *dd += u[2 + mode] * -UniformShaft::end_shape(mode)[end];
            }
        }
        d
    }
}

/// The distributed shaft as an element on u = [θ_from, θ_to, η_0 … η_N]:
/// K = [[K_r, −K_r Φ], [−Φᵀ K_r, Φᵀ K_r Φ + diag(k_n)]], M = diag(0, 0, m_n), C = diag(0, 0, c_n),
/// with K_r the inverse of the exact residual end flexibility and Φ the 2 × (N+1) end mode shapes.
impl Element for UniformShaft {
    fn modal_dofs(&self) -> usize {
        self.modes + 1
    }

    fn stamp(&self, _omega: f64) -> Stamp {
        let nm = self.modes + 1;
        let dim = 2 + nm;
        let kr = self.residual_end_stiffness();
        let phi: Vec<[f64; 2]> = (0..nm).map(UniformShaft::end_shape).collect();
        let mut k = vec![vec![0.0; dim]; dim];
        let mut m = vec![vec![0.0; dim]; dim];
        let mut c = vec![vec![0.0; dim]; dim];
        for a in 0..2 {
            for b in 0..2 {
                k[a][b] = kr[a][b];
            }
            for n in 0..nm {
                // (K_r Φ)[a][n]
                let krphi = kr[a][0] * phi[n][0] + kr[a][1] * phi[n][1];
                k[a][2 + n] = -krphi;
                k[2 + n][a] = -krphi;
            }
        }
        for p in 0..nm {
            for q in 0..nm {
                let mut v = 0.0;
                for a in 0..2 {
                    for b in 0..2 {
                        v += phi[p][a] * kr[a][b] * phi[q][b];
                    }
                }
                k[2 + p][2 + q] = v;
            }
            k[2 + p][2 + p] += self.modal_stiffness(p);
            m[2 + p][2 + p] = self.modal_inertia(p);
            c[2 + p][2 + p] = self.modal_damping(p);
        }
        Stamp { stiffness: k, damping: c, mass: m }
    }

    /// ½dᵀK_r d + Σ ½k_n η_n² with d = θ_ends − Φη: each part from its own stiffness.
    fn strain_energy(&self, _omega: f64, u: &[f64]) -> f64 {
        let kr = self.residual_end_stiffness();
        let [a, b] = self.residual_twists(u);
        let mut e = 0.5 * (kr[0][0] * a * a + 2.0 * kr[0][1] * a * b + kr[1][1] * b * b);
        for mode in 1..=self.modes {
            e += 0.5 * self.modal_stiffness(mode) * u[2 + mode] * u[2 + mode];
        }
        e
    }

    fn elastic_forces(&self, _omega: f64, u: &[f64], out: &mut [f64]) {
        let kr = self.residual_end_stiffness();
        let [a, b] = self.residual_twists(u);
        let r = [kr[0][0] * a + kr[0][1] * b, kr[0][1] * a + kr[1][1] * b];
        out.iter_mut().for_each(|o| *o = 0.0);
        for (end, re) in r.iter().enumerate() {
            out[end] += re;
            for mode in 0..=self.modes {
                out[2 + mode] += re * -UniformShaft::end_shape(mode)[end];
            }
        }
        for mode in 1..=self.modes {
            out[2 + mode] += self.modal_stiffness(mode) * u[2 + mode];
        }
    }

    /// `NAME` and `NAME.from`: the torque at the `from` end (row 0 of K·u); `NAME.to`: the torque delivered at
    /// the `to` end (−row 1).
    fn outputs(&self, name: &str, element: usize, map: &[Combination]) -> Vec<Output> {
        let kl = self.stamp(0.0).stiffness;
        let mut outputs = Vec::new();
        for (row, sign, suffix) in [(0usize, 1.0, "from"), (1, -1.0, "to")] {
            let mut terms = Vec::new();
            for (col, comb) in map.iter().enumerate() {
                for &(d, cf) in comb {
                    terms.push((d, sign * kl[row][col] * cf));
                }
            }
            let terms = crate::assembly::merge(terms);
            let kind = OutputKind::ShaftEndTorque { element, to_end: row == 1 };
            if row == 0 {
                outputs.push(Output {
                    name: name.to_string(),
                    kind: kind.clone(),
                    terms: terms.clone(),
                    law: TorqueLaw::Direct,
                    alias: true,
                });
            }
            outputs.push(Output {
                name: format!("{name}.{suffix}"),
                kind,
                terms,
                law: TorqueLaw::Direct,
                alias: false,
            });
        }
        outputs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shaft() -> UniformShaft {
        UniformShaft {
            length: 18.0,
            outer_diameter: 0.42,
            inner_diameter: 0.0,
            shear_modulus: 80e9,
            density: 7850.0,
            modes: 3,
            damping_ratio: 0.0,
        }
    }

    #[test]
    fn residual_equals_series_tail() {
        let s = shaft();
        let r = s.residual_end_flexibility(3);
        let (mut aa, mut ab) = (0.0, 0.0);
        for n in (4..2_000_000).rev() {
            let k = s.modal_stiffness(n);
            let y = UniformShaft::end_shape(n);
            aa += y[0] * y[0] / k;
            ab += y[0] * y[1] / k;
        }
        // the series tail beyond 2e6 is ~1/(2e6) of the sum: compare to that accuracy
        assert!((r[0][0] - aa).abs() / aa < 2e-6);
        assert!((r[0][1] - ab).abs() / ab.abs() < 1e-6);
    }

    #[test]
    fn full_flexibility_gives_cantilever_twist() {
        // held at x = 0 by an equal and opposite end torque: twist = [−1, 1]·G·[−1, 1]ᵀ·T = T·L/(GJ)
        let s = shaft();
        let g = s.end_flexibility();
        let twist = g[0][0] - g[0][1] - g[1][0] + g[1][1];
        assert!((twist - s.length / s.torsional_rigidity()).abs() / twist < 1e-15);
    }
}
