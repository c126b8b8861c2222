//! Damped eigenpairs from the undamped modes: the quadratic problem Q(λ)x = (λ²M + λC + K)x = 0 projected onto
//! a real trial subspace, expanded by preconditioned residuals until the wanted Ritz values settle.
//!
//! Why: the Arnoldi route of [`Qep::nearest`] works on the 2n-dimensional first-order form and keeps every
//! Arnoldi vector (O(n·steps) memory, O(n·steps²) reorthogonalisation), then polishes every pair with a complex
//! sparse LU of Q(λ) per pair per step. For a drive train the lowest undamped modes Φ already span the damped
//! modes to first order in the damping, so:
//!
//! 1. V = Φ (M-orthonormalised), the Galerkin projection VᵀQ(λ)V y = 0 (a small dense QEP, solved by
//!    [`dense_shift_invert`]) gives Ritz pairs (λ, x = Vy); the projection with a real V keeps conjugate pairs
//!    conjugate, and for the complex-symmetric Q(λ) a Ritz value's error is of the order of the square of its
//!    vector's error (the two-sided Rayleigh functional is stationary);
//! 2. each wanted pair whose Ritz value still moves adds P⁻¹Re r and P⁻¹Im r, r = Q(λ)x, to V, with one
//!    factorisation P = K + τM (symmetric positive definite, shared by all pairs and rounds): after the
//!    projection r holds only directions outside V, mostly higher modes, for which P⁻¹ is close to Q(λ)⁻¹ (the
//!    first round is the residual correction K⁻¹Cφ);
//! 3. a pair is settled when its Ritz value moves by less than [`SETTLED`] (relative) between rounds.
//!
//! Memory is O(n·dim V) with dim V ≤ [`MAX_DIM`]; the caller reports each pair's residual as for the other
//! route and polishes a pair that misses the tolerance. `None` means the subspace did not settle or did not
//! hold enough pairs: the caller then takes the Arnoldi route.
//!
//! References: Voss (2004), "An Arnoldi method for nonlinear eigenvalue problems", BIT 44 (nonlinear
//! Arnoldi / residual expansion); Tisseur & Meerbergen (2001), SIAM Review 43, §6 (projection of a QEP).

use super::qep::{Qep, dense_shift_invert, select};
use crate::error::ComputeError;
use faer::{Accum, Mat, MatMut, MatRef, Par, c64};

/// z ← P⁻¹z with P symmetric positive definite (K + τM) [rad/N·m].
pub type Precondition<'a> = dyn FnMut(&mut [f64]) -> Result<(), ComputeError> + 'a;

/// Most expansion rounds [-].
const MAX_ROUNDS: usize = 10;

/// Largest subspace dimension: bounds memory at n·MAX_DIM values and the dense projected problem [-].
const MAX_DIM: usize = 400;

/// A Ritz value is settled when it moves less than this between two rounds, relative to |λ| [-]. The
/// expansions reduce the error by a factor of about (ω_wanted/ω_next-basis-mode)² per round, so the remaining
/// error is below this change; 1e-11 keeps two digits of margin to the 1e-9 that the tests demand.
const SETTLED: f64 = 1e-11;

/// A Ritz value that moves by less than this, relative, and no less than half its previous move, is at the
/// rounding floor of the projected matrices (assembled K with a wide spectrum) and counts as settled [-].
const FLOOR: f64 = 1e-9;

/// An M-orthonormal real basis, column-major n × dim, with the projections of K, C and M onto it.
struct Subspace<'q, 'a> {
    qep: &'q Qep<'a>,
    v: Vec<f64>,
    dim: usize,
    kp: Mat<f64>,
    cp: Mat<f64>,
    mp: Mat<f64>,
}

impl<'q, 'a> Subspace<'q, 'a> {
    fn new(qep: &'q Qep<'a>) -> Self {
        Subspace { qep, v: Vec::new(), dim: 0, kp: Mat::zeros(0, 0), cp: Mat::zeros(0, 0), mp: Mat::zeros(0, 0) }
    }

    fn n(&self) -> usize {
        self.qep.pattern.n()
    }

    fn basis(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.v, self.n(), self.dim)
    }

    /// A·x for A one of the problem's matrices (values on the pattern).
    fn times(&self, a: &[f64], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        self.qep.pattern.mul_add(a, x, &mut y);
        y
    }

    /// Append the columns of `block` (each of length n), M-orthonormalised against the basis (block classical
    /// Gram–Schmidt, twice) and among themselves (the eigen-decomposition of their Gram matrix, twice: all in
    /// matrix products); directions that keep less than 1e-10 of their M-norm are dropped. Returns the number
    /// of columns added.
    fn add(&mut self, block: Vec<Vec<f64>>) -> usize {
        let n = self.n();
        let m = self.qep.m;
        let mut t: Vec<f64> = Vec::with_capacity(n * block.len());
        for mut c in block {
            let size = dotr(&c, &self.times(m, &c)).max(0.0).sqrt();
            if size > 0.0 && size.is_finite() && c.iter().all(|v| v.is_finite()) {
                c.iter_mut().for_each(|v| *v /= size);
                t.extend_from_slice(&c);
            }
        }
        let mut b = t.len() / n;
        if b == 0 {
            return 0;
        }
        let m_times = |t: &[f64], b: usize| {
            let mut mt = vec![0.0; n * b];
            for j in 0..b {
                self.qep.pattern.mul_add(m, &t[j * n..(j + 1) * n], &mut mt[j * n..(j + 1) * n]);
            }
            mt
        };
        for pass in 0..2 {
            if self.dim > 0 {
                let mt = m_times(&t, b);
                let mut h = Mat::<f64>::zeros(self.dim, b);
                let mtr = MatRef::from_column_major_slice(&mt, n, b);
                faer::linalg::matmul::matmul(h.as_mut(), Accum::Replace, self.basis().transpose(), mtr, 1.0, Par::Seq);
                let tm = MatMut::from_column_major_slice_mut(&mut t, n, b);
                faer::linalg::matmul::matmul(tm, Accum::Add, self.basis(), h.as_ref(), -1.0, Par::Seq);
            }
            // G = TᵀMT = UΛUᵀ; T·U·Λ^-1/2 over the kept directions is M-orthonormal
            let mt = m_times(&t, b);
            let (tr, mtr) = (MatRef::from_column_major_slice(&t, n, b), MatRef::from_column_major_slice(&mt, n, b));
            let mut g = Mat::<f64>::zeros(b, b);
            faer::linalg::matmul::matmul(g.as_mut(), Accum::Replace, tr.transpose(), mtr, 1.0, Par::Seq);
            let g = Mat::<f64>::from_fn(b, b, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
            let Ok(evd) = g.self_adjoint_eigen(faer::Side::Lower) else { return 0 };
            // the columns had unit M-norm before the projection: 1e-20 of it is 1e-10 of their length; the
            // second pass only keeps what the first did (its Gram matrix is the identity to rounding)
            let floor = if pass == 0 { 1e-20 } else { 1e-2 };
            let keep: Vec<usize> = (0..b).filter(|&i| evd.S()[i] > floor && evd.S()[i].is_finite()).collect();
            if keep.is_empty() {
                return 0;
            }
            let w = Mat::<f64>::from_fn(b, keep.len(), |i, j| evd.U()[(i, keep[j])] / evd.S()[keep[j]].sqrt());
            let mut next = vec![0.0; n * keep.len()];
            let nm = MatMut::from_column_major_slice_mut(&mut next, n, keep.len());
            faer::linalg::matmul::matmul(nm, Accum::Replace, tr, w.as_ref(), 1.0, Par::Seq);
            t = next;
            b = keep.len();
        }
        let added = b.min(MAX_DIM.saturating_sub(self.dim));
        if added == 0 {
            return 0;
        }
        let old = self.dim;
        self.v.extend_from_slice(&t[..n * added]);
        drop(t);
        self.dim += added;
        // projections of the new columns, a few at a time (the products need n values per column); M's is the
        // identity: the basis is M-orthonormal to rounding (two passes)
        let dim = self.dim;
        let grow =
            |a: &Mat<f64>| Mat::<f64>::from_fn(dim, dim, |i, j| if i < old && j < old { a[(i, j)] } else { 0.0 });
        let (mut kp, mut cp) = (grow(&self.kp), grow(&self.cp));
        self.mp = Mat::<f64>::identity(dim, dim);
        let values = [self.qep.k, self.qep.c];
        const CHUNK: usize = 16;
        let mut start = old;
        while start < dim {
            let w = CHUNK.min(dim - start);
            for (a, proj) in values.iter().zip([&mut kp, &mut cp]) {
                let mut aw = vec![0.0; n * w];
                for j in 0..w {
                    let col = &self.v[(start + j) * n..(start + j + 1) * n];
                    self.qep.pattern.mul_add(a, col, &mut aw[j * n..(j + 1) * n]);
                }
                let mut h = Mat::<f64>::zeros(dim, w);
                let awr = MatRef::from_column_major_slice(&aw, n, w);
                faer::linalg::matmul::matmul(h.as_mut(), Accum::Replace, self.basis().transpose(), awr, 1.0, Par::Seq);
                for j in 0..w {
                    for i in 0..dim {
                        // symmetric matrices: one triangle computed, both filled
                        proj[(i, start + j)] = h[(i, j)];
                        proj[(start + j, i)] = h[(i, j)];
                    }
                }
            }
            start += w;
        }
        (self.kp, self.cp) = (kp, cp);
        added
    }

    /// x_j = V·y_j for every pair, as one product (V is read once: it is the largest array here).
    fn lift(&self, chosen: &[Chosen]) -> Vec<Vec<c64>> {
        let n = self.n();
        let s = chosen.len();
        let y = Mat::<f64>::from_fn(self.dim, 2 * s, |i, j| {
            let c = chosen[j / 2].1[i];
            if j % 2 == 0 { c.re } else { c.im }
        });
        let mut x = Mat::<f64>::zeros(n, 2 * s);
        faer::linalg::matmul::matmul(x.as_mut(), Accum::Replace, self.basis(), y.as_ref(), 1.0, Par::Seq);
        (0..s).map(|j| (0..n).map(|i| c64::new(x[(i, 2 * j)], x[(i, 2 * j + 1)])).collect()).collect()
    }
}

/// A wanted Ritz pair: eigenvalue, coefficients in the basis, rigid-body zero.
type Chosen = (c64, Vec<c64>, bool);

impl Qep<'_> {
    /// Eigenpairs nearest σ (< 0) from the real trial vectors `start` (the undamped modes), by the projection
    /// described in the module docs, with the same selection as [`Qep::nearest`]: at least `pairs`
    /// complex-conjugate pairs (one of each, Im λ > 0) and every real eigenvalue at least as near σ as the
    /// farthest of them. Pairs are not polished here; their residual is computed. `None` when the subspace does
    /// not settle within `MAX_ROUNDS` (10) rounds or does not hold `pairs` pairs.
    pub fn nearest_projected(
        &self,
        sigma: f64,
        pairs: usize,
        start: &[Vec<f64>],
        precondition: &mut Precondition<'_>,
    ) -> Result<Option<Vec<super::qep::QepPair>>, ComputeError> {
        let mut sub = Subspace::new(self);
        sub.add(start.to_vec());
        let mut previous: Vec<(c64, f64)> = Vec::new();
        for round in 0..=MAX_ROUNDS {
            let ritz = dense_shift_invert(&sub.kp, &sub.cp, &sub.mp, sigma)?;
            let zero = zero_radius(&sub, sigma);
            let Some(chosen) = choose(ritz, sigma, pairs, zero) else {
                if round == MAX_ROUNDS || sub.dim >= MAX_DIM {
                    return Ok(None);
                }
                // too few pairs in the subspace yet: expand by all of them
                let block = self.expansions(
                    &sub,
                    &select_all(&dense_shift_invert(&sub.kp, &sub.cp, &sub.mp, sigma)?),
                    precondition,
                )?;
                if sub.add(block) == 0 {
                    return Ok(None);
                }
                continue;
            };
            // each value's move since the last round, from the nearest previous value (∞ in the first round)
            let moves: Vec<f64> = chosen
                .iter()
                .map(|(l, _, _)| previous.iter().map(|(p, _)| (p - l).norm()).fold(f64::INFINITY, f64::min))
                .collect();
            let last_move = |l: &c64| {
                previous
                    .iter()
                    .min_by(|a, b| (a.0 - l).norm().total_cmp(&(b.0 - l).norm()))
                    .map_or(f64::INFINITY, |p| p.1)
            };
            let unsettled: Vec<Chosen> = chosen
                .iter()
                .zip(&moves)
                .filter(|&((l, _, z), &mv)| {
                    let scale = l.norm().max(zero);
                    let settled = mv <= SETTLED * scale || (mv <= FLOOR * scale && mv > 0.5 * last_move(l));
                    !*z && !settled
                })
                .map(|(c, _)| c.clone())
                .collect();
            if unsettled.is_empty() {
                let lifted = sub.lift(&chosen);
                let out: Vec<super::qep::QepPair> = chosen
                    .into_iter()
                    .zip(lifted)
                    .map(|((l, _, z), x)| {
                        let nx = normc(&x);
                        let x: Vec<c64> = x.into_iter().map(|v| v / nx).collect();
                        let value = if z { c64::new(0.0, 0.0) } else { l };
                        let residual = self.residual(value, &x);
                        (super::qep::QepPair { value, vector: x, residual }, z)
                    })
                    .map(|(p, _)| p)
                    .collect();
                return Ok(Some(out));
            }
            if round == MAX_ROUNDS {
                return Ok(None);
            }
            previous = chosen.iter().zip(&moves).map(|(c, &mv)| (c.0, mv)).collect();
            let block = self.expansions(&sub, &unsettled, precondition)?;
            let added = sub.add(block);
            if added == 0 {
                return Ok(None);
            }
        }
        Ok(None)
    }

    /// P⁻¹Re r and P⁻¹Im r of each pair's residual r = Q(λ)x (real part only for a real λ).
    fn expansions(
        &self,
        sub: &Subspace<'_, '_>,
        chosen: &[Chosen],
        precondition: &mut Precondition<'_>,
    ) -> Result<Vec<Vec<f64>>, ComputeError> {
        let mut block = Vec::with_capacity(2 * chosen.len());
        for ((l, _, _), x) in chosen.iter().zip(sub.lift(chosen)) {
            let (xr, xi): (Vec<f64>, Vec<f64>) = x.iter().map(|z| (z.re, z.im)).unzip();
            let (kr, ki) = (sub.times(self.k, &xr), sub.times(self.k, &xi));
            let (cr, ci) = (sub.times(self.c, &xr), sub.times(self.c, &xi));
            let (mr, mi) = (sub.times(self.m, &xr), sub.times(self.m, &xi));
            let l2 = l * l;
            let mut rr = Vec::with_capacity(xr.len());
            let mut ri = Vec::with_capacity(xr.len());
            for i in 0..xr.len() {
                let cx = c64::new(cr[i], ci[i]);
                let mx = c64::new(mr[i], mi[i]);
                let r = c64::new(kr[i], ki[i]) + l * cx + l2 * mx;
                rr.push(r.re);
                ri.push(r.im);
            }
            precondition(&mut rr)?;
            block.push(rr);
            if l.im != 0.0 {
                precondition(&mut ri)?;
                block.push(ri);
            }
        }
        Ok(block)
    }
}

/// Every finite Ritz pair, for an expansion when the subspace holds too few pairs.
fn select_all(ritz: &[(c64, Vec<c64>)]) -> Vec<Chosen> {
    ritz.iter().filter(|(l, _)| l.re.is_finite() && l.im >= 0.0).map(|(l, y)| (*l, y.clone(), false)).collect()
}

/// The selection of [`Qep::nearest`]: classify (rigid-body zero, real, one of a conjugate pair), sort by the
/// distance to σ, take pairs until `pairs` complex ones and every real one within their radius. `None` when
/// fewer than `pairs` complex pairs exist.
/// The radius within which a Ritz value counts as the rigid-body zero [rad/s]: 10⁻⁶·|σ|, or the split of a
/// defective double zero by the rounding of the projected matrices, ≈ √ε·ω_max with ω_max² the largest
/// projected stiffness per unit mass (the basis is M-orthonormal), with a margin of 8, when that is larger.
///
/// Why: a free train with relative dampers only has λ = 0 twice with one eigenvector (a Jordan block); rounding
/// of ε·‖K_p‖ splits it into a pair ±i·√ε·ω_max that wanders from round to round, so without this radius it
/// never settles and the projection gives up for the Arnoldi route (measured: 1.8·10⁻⁶·|σ| on a free chain of
/// 10 000 equal inertias, ten wasted rounds). A physical eigenvalue inside the radius cannot be told from the
/// split zero in this arithmetic either.
fn zero_radius(sub: &Subspace<'_, '_>, sigma: f64) -> f64 {
    let k_max = (0..sub.dim).map(|i| sub.kp[(i, i)].abs()).fold(0.0f64, f64::max);
    (1e-6 * sigma.abs()).max(8.0 * f64::EPSILON.sqrt() * k_max.sqrt())
}

/// [`select`] when it finds `pairs` conjugate pairs, else `None`.
fn choose(ritz: Vec<(c64, Vec<c64>)>, sigma: f64, pairs: usize, zero: f64) -> Option<Vec<Chosen>> {
    let (out, found) = select(ritz, sigma, pairs, zero);
    (found >= pairs).then_some(out)
}

fn dotr(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normc(v: &[c64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}
