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
//! route and polishes a pair that misses the tolerance. Each round costs O(n·dim V) per added column: the new
//! columns are orthonormalised against V and projected (the projected matrices are extended, not rebuilt),
//! and only the wanted pairs are lifted.
//!
//! Both cores: the tall products run over fixed blocks of [`ROWS`] rows (sums over blocks added in block
//! order) and the per-column work (sparse products, preconditioner solves, residuals) one column per task, so
//! every number is the same for any thread count. `None` means the subspace did not settle or did not
//! hold enough pairs: the caller then takes the Arnoldi route.
//!
//! References: Voss (2004), "An Arnoldi method for nonlinear eigenvalue problems", BIT 44 (nonlinear
//! Arnoldi / residual expansion); Tisseur & Meerbergen (2001), SIAM Review 43, §6 (projection of a QEP).

use super::dense::right_multiply_in_place;
use super::qep::{Qep, dense_shift_invert, select};
use crate::error::ComputeError;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, c64};
use rayon::prelude::*;

/// z ← P⁻¹z with P symmetric positive definite (K + τM) [rad/N·m]. Called from several threads at once.
pub type Precondition<'a> = dyn Fn(&mut [f64]) -> Result<(), ComputeError> + Sync + 'a;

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

/// Rows per block of the tall products (n × d by d × b, and n × d transposed by n × b): a fixed blocking,
/// so that each sum is taken in the same order for any number of threads [-].
const ROWS: usize = 8192;

/// New columns projected onto K and C at a time: bounds the temporary products at 2·n·COLUMNS values [-].
const COLUMNS: usize = 16;

/// The (start, length) of each block of [`ROWS`] rows of 0..n.
fn row_blocks(n: usize) -> Vec<(usize, usize)> {
    (0..n.div_ceil(ROWS)).map(|k| (k * ROWS, ROWS.min(n - k * ROWS))).collect()
}

/// Aᵀ·B for A (n × p) and B (n × q): one product per block of rows (in parallel), added in block order.
fn tn(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let (p, q) = (a.ncols(), b.ncols());
    let parts: Vec<Mat<f64>> = row_blocks(a.nrows())
        .into_par_iter()
        .map(|(r, len)| {
            let mut h = Mat::<f64>::zeros(p, q);
            matmul(h.as_mut(), Accum::Replace, a.subrows(r, len).transpose(), b.subrows(r, len), 1.0, Par::Seq);
            h
        })
        .collect();
    let mut out = Mat::<f64>::zeros(p, q);
    for h in &parts {
        for j in 0..q {
            for i in 0..p {
                out[(i, j)] += h[(i, j)];
            }
        }
    }
    out
}

/// out ← (or +=, by `accum`) α·A·H for A (n × p), H (p × q), out column-major n × q: blocks of rows in parallel.
fn nn(out: &mut [f64], a: MatRef<'_, f64>, h: MatRef<'_, f64>, accum: Accum, alpha: f64) {
    let n = a.nrows();
    let mut rest = MatMut::from_column_major_slice_mut(out, n, h.ncols());
    let mut views = Vec::new();
    for (r, len) in row_blocks(n) {
        let (top, bottom) = rest.split_at_row_mut(len);
        views.push((r, top));
        rest = bottom;
    }
    views.into_par_iter().for_each(|(r, v)| {
        let len = v.nrows();
        matmul(v, accum, a.subrows(r, len), h, alpha, Par::Seq);
    });
}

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
        MatRef::from_column_major_slice(&self.v[..self.n() * self.dim], self.n(), self.dim)
    }

    /// Append the columns of `block` (each of length n): copied behind the basis, then [`Subspace::take_tail`].
    fn add(&mut self, block: &[&[f64]]) -> usize {
        let n = self.n();
        self.v.truncate(n * self.dim);
        self.v.reserve(n * block.len());
        for c in block {
            self.v.extend_from_slice(c);
        }
        self.take_tail()
    }

    /// The columns stored behind the basis (`v[n·dim..]`), M-orthonormalised in place against the basis (block
    /// classical Gram–Schmidt, twice) and among themselves (the eigen-decomposition of their Gram matrix,
    /// twice: all in matrix products), become part of it; directions that keep less than 1e-10 of their M-norm
    /// are dropped. The M-products of the new columns are formed [`COLUMNS`] at a time and the change of basis
    /// within them one block of [`ROWS`] rows at a time, so the work space beyond the basis is O(n·COLUMNS), not
    /// another copy of the new columns. Returns the number of columns added.
    fn take_tail(&mut self) -> usize {
        let n = self.n();
        let old = self.dim;
        let m = self.qep.m;
        let b0 = self.v.len() / n - old;
        // unit M-norm; unusable columns (zero, not finite) dropped, the others moved up
        let sizes: Vec<f64> = self.v[n * old..]
            .par_chunks(n)
            .map(|c| {
                if !c.iter().all(|v| v.is_finite()) {
                    return 0.0;
                }
                let mut mc = vec![0.0; n];
                self.qep.pattern.mul_add(m, c, &mut mc);
                let size = dotr(c, &mc).max(0.0).sqrt();
                if size.is_finite() { size } else { 0.0 }
            })
            .collect();
        let mut b = 0;
        for (j, &size) in sizes.iter().enumerate().take(b0) {
            if size > 0.0 {
                let (from, to) = (n * (old + j), n * (old + b));
                self.v.copy_within(from..from + n, to);
                b += 1;
            }
        }
        self.v.truncate(n * (old + b));
        let usable: Vec<f64> = sizes.into_iter().filter(|&s| s > 0.0).collect();
        self.v[n * old..].par_chunks_mut(n).zip(&usable).for_each(|(t, &size)| t.iter_mut().for_each(|t| *t /= size));
        if b == 0 {
            return 0;
        }
        // one work space for every product of this call (M·t, K·w, C·w), reused: fresh n × COLUMNS arrays each time
        // cost a page fault per 4 KiB at 10⁶ DOFs
        let mut work: Vec<f64> = Vec::with_capacity(2 * n * COLUMNS.min(b));
        for pass in 0..2 {
            let (head, t) = self.v.split_at_mut(n * old);
            let basis = MatRef::from_column_major_slice(head, n, old);
            if old > 0 {
                // t_j ← t_j − V·Vᵀ(M t_j), a few columns at a time
                for chunk in t.chunks_mut(n * COLUMNS) {
                    let w = chunk.len() / n;
                    self.qep.times_cols_into(m, chunk, &mut work);
                    let h = tn(basis, MatRef::from_column_major_slice(&work, n, w));
                    nn(chunk, basis, h.as_ref(), Accum::Add, -1.0);
                }
            }
            // G = TᵀMT = UΛUᵀ; T·U·Λ^-1/2 over the kept directions is M-orthonormal
            let mut g = Mat::<f64>::zeros(b, b);
            for (c, chunk) in t.chunks(n * COLUMNS).enumerate() {
                let w = chunk.len() / n;
                self.qep.times_cols_into(m, chunk, &mut work);
                let part = tn(MatRef::from_column_major_slice(t, n, b), MatRef::from_column_major_slice(&work, n, w));
                g.as_mut().subcols_mut(c * COLUMNS, w).copy_from(part.as_ref());
            }
            let g = Mat::<f64>::from_fn(b, b, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
            // already M-orthonormal to rounding (the undamped modes, or columns that the projection did not
            // shorten): kept as they are, without the second pass
            let identity = (0..b).all(|j| (0..b).all(|i| (g[(i, j)] - f64::from(u8::from(i == j))).abs() <= 1e-14));
            if pass == 0 && identity {
                break;
            }
            let Ok(evd) = g.self_adjoint_eigen(faer::Side::Lower) else {
                self.v.truncate(n * old);
                return 0;
            };
            // the columns had unit M-norm before the projection: 1e-20 of it is 1e-10 of their length; the
            // second pass only keeps what the first did (its Gram matrix is the identity to rounding)
            let floor = if pass == 0 { 1e-20 } else { 1e-2 };
            let keep: Vec<usize> = (0..b).filter(|&i| evd.S()[i] > floor && evd.S()[i].is_finite()).collect();
            if keep.is_empty() {
                self.v.truncate(n * old);
                return 0;
            }
            let w = Mat::<f64>::from_fn(b, keep.len(), |i, j| evd.U()[(i, keep[j])] / evd.S()[keep[j]].sqrt());
            right_multiply_in_place(t, n, b, w.as_ref());
            b = keep.len();
            self.v.truncate(n * (old + b));
        }
        let added = b.min(MAX_DIM.saturating_sub(old));
        self.v.truncate(n * (old + added));
        if added == 0 {
            return 0;
        }
        self.dim = old + added;
        // projections of the new columns, a few at a time (the products need n values per column); M's is the
        // identity: the basis is M-orthonormal to rounding (two passes)
        let dim = self.dim;
        let grow =
            |a: &Mat<f64>| Mat::<f64>::from_fn(dim, dim, |i, j| if i < old && j < old { a[(i, j)] } else { 0.0 });
        let (mut kp, mut cp) = (grow(&self.kp), grow(&self.cp));
        self.mp = Mat::<f64>::identity(dim, dim);
        let mut start = old;
        while start < dim {
            let w = COLUMNS.min(dim - start);
            // K·w_j for the first w columns, C·w_j for the next w
            zeroed(&mut work, 2 * n * w);
            let new = &self.v[start * n..(start + w) * n];
            work.par_chunks_mut(n).enumerate().for_each(|(c, y)| {
                let (a, j) = if c < w { (self.qep.k, c) } else { (self.qep.c, c - w) };
                self.qep.pattern.mul_add(a, &new[j * n..(j + 1) * n], y);
            });
            let h = tn(self.basis(), MatRef::from_column_major_slice(&work, n, 2 * w));
            for (proj, off) in [(&mut kp, 0), (&mut cp, w)] {
                for j in 0..w {
                    for i in 0..dim {
                        // symmetric matrices: one triangle computed, both filled
                        proj[(i, start + j)] = h[(i, off + j)];
                        proj[(start + j, i)] = h[(i, off + j)];
                    }
                }
            }
            start += w;
        }
        (self.kp, self.cp) = (kp, cp);
        added
    }

    /// The pairs' vectors x_j = V·y_j as complex vectors, the basis consumed: V·Y is formed in V's own storage
    /// ([`right_multiply_in_place`], when there are no more of Re x_j, Im x_j than columns of V) and each vector
    /// taken from its end, the storage shortened behind it, so that the basis and the vectors are not held at
    /// once (at 10⁶ DOFs and 30 pairs: 480 MB less at the peak).
    fn into_lifted(mut self, chosen: &[Chosen]) -> Vec<Vec<c64>> {
        let n = self.n();
        let s = chosen.len();
        let pair = |x: &[f64]| -> Vec<c64> {
            let (re, im) = x.split_at(n);
            re.iter().zip(im).map(|(&a, &b)| c64::new(a, b)).collect()
        };
        if 2 * s > self.dim {
            let mut lifted = vec![0.0; n * 2 * s];
            lift_into(self.basis(), chosen, &mut lifted);
            drop(self);
            return lifted.chunks(2 * n).map(pair).collect();
        }
        right_multiply_in_place(&mut self.v, n, self.dim, coefficients(self.dim, chosen).as_ref());
        let mut out = Vec::with_capacity(s);
        for j in (0..s).rev() {
            out.push(pair(&self.v[2 * j * n..2 * (j + 1) * n]));
            self.v.truncate(2 * j * n);
            self.v.shrink_to_fit();
        }
        out.reverse();
        out
    }
}

/// Y = [Re y_1, Im y_1, Re y_2, …] (dim × 2s): the pairs' coefficients in the basis as real columns.
fn coefficients(dim: usize, chosen: &[Chosen]) -> Mat<f64> {
    Mat::<f64>::from_fn(dim, 2 * chosen.len(), |i, j| {
        let c = chosen[j / 2].1[i];
        if j % 2 == 0 { c.re } else { c.im }
    })
}

/// `out` ← the lifted pairs V·y_j, column-major n × 2s (Re x_j then Im x_j), V = `basis`, one product (V is
/// read once: it is the largest array here).
fn lift_into(basis: MatRef<'_, f64>, chosen: &[Chosen], out: &mut [f64]) {
    nn(out, basis, coefficients(basis.ncols(), chosen).as_ref(), Accum::Replace, 1.0);
}

/// A wanted Ritz pair: eigenvalue, coefficients in the basis, rigid-body zero.
type Chosen = (c64, Vec<c64>, bool);

impl Qep<'_> {
    /// A·x for each column of `x` (column-major, n rows), one column per task.
    fn times_cols_into(&self, a: &[f64], x: &[f64], y: &mut Vec<f64>) {
        let n = self.pattern.n();
        zeroed(y, x.len());
        y.par_chunks_mut(n).zip(x.par_chunks(n)).for_each(|(y, x)| self.pattern.mul_add(a, x, y));
    }

    /// Eigenpairs nearest σ (< 0) from the real trial vectors `start` (the undamped modes), by the projection
    /// described in the module docs, with the same selection as [`Qep::nearest`]: at least `pairs`
    /// complex-conjugate pairs (one of each, Im λ > 0) and every real eigenvalue at least as near σ as the
    /// farthest of them. Pairs are not polished here; their residual is computed. `None` when the subspace does
    /// not settle within `MAX_ROUNDS` (10) rounds or does not hold `pairs` pairs.
    pub fn nearest_projected(
        &self,
        sigma: f64,
        pairs: usize,
        start: &[&[f64]],
        precondition: &Precondition<'_>,
    ) -> Result<Option<Vec<super::qep::QepPair>>, ComputeError> {
        let mut sub = Subspace::new(self);
        sub.add(start);
        let mut previous: Vec<(c64, f64)> = Vec::new();
        for round in 0..=MAX_ROUNDS {
            let ritz = dense_shift_invert(&sub.kp, &sub.cp, &sub.mp, sigma)?;
            let zero = zero_radius(&sub, sigma);
            let all = select_all(&ritz);
            let Some(chosen) = choose(ritz, sigma, pairs, zero) else {
                if round == MAX_ROUNDS || sub.dim >= MAX_DIM {
                    return Ok(None);
                }
                // too few pairs in the subspace yet: expand by all of them
                if self.expand(&mut sub, &all, precondition)? == 0 {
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
                let lifted = sub.into_lifted(&chosen);
                let out: Vec<super::qep::QepPair> = chosen
                    .into_par_iter()
                    .zip(lifted)
                    .map(|((l, _, z), x)| {
                        let nx = normc(&x);
                        let x: Vec<c64> = x.into_iter().map(|v| v / nx).collect();
                        let value = if z { c64::new(0.0, 0.0) } else { l };
                        let residual = self.residual(value, &x);
                        super::qep::QepPair { value, vector: x, residual }
                    })
                    .collect();
                return Ok(Some(out));
            }
            if round == MAX_ROUNDS {
                return Ok(None);
            }
            previous = chosen.iter().zip(&moves).map(|(c, &mv)| (c.0, mv)).collect();
            if self.expand(&mut sub, &unsettled, precondition)? == 0 {
                return Ok(None);
            }
        }
        Ok(None)
    }

    /// Expand the subspace by P⁻¹Re r and P⁻¹Im r of each pair's residual r = Q(λ)x (the real part only for a
    /// real λ), one pair per task: the columns are formed behind the basis, in the space they take in it
    /// ([`Subspace::take_tail`]). Returns the number of columns added.
    fn expand(
        &self,
        sub: &mut Subspace<'_, '_>,
        chosen: &[Chosen],
        precondition: &Precondition<'_>,
    ) -> Result<usize, ComputeError> {
        let n = self.pattern.n();
        let dim = sub.dim;
        sub.v.truncate(n * dim);
        sub.v.resize(n * (dim + 2 * chosen.len()), 0.0);
        let (head, x) = sub.v.split_at_mut(n * dim);
        lift_into(MatRef::from_column_major_slice(head, n, dim), chosen, x);
        let (col_ptr, row_idx) = (self.pattern.col_ptr(), self.pattern.row_idx());
        x.par_chunks_mut(2 * n).zip(chosen).try_for_each(|(x, (l, _, _))| {
            let l2 = l * l;
            let mut r = vec![c64::new(0.0, 0.0); n];
            let (xr, xi) = x.split_at(n);
            for j in 0..n {
                let xj = c64::new(xr[j], xi[j]);
                for p in col_ptr[j]..col_ptr[j + 1] {
                    let q = c64::new(self.k[p], 0.0) + l * self.c[p] + l2 * self.m[p];
                    r[row_idx[p]] += q * xj;
                }
            }
            let (rr, ri) = x.split_at_mut(n);
            for (i, z) in r.iter().enumerate() {
                rr[i] = z.re;
                ri[i] = z.im;
            }
            precondition(rr)?;
            if l.im != 0.0 {
                precondition(ri)?;
            }
            Ok::<(), ComputeError>(())
        })?;
        // a real λ keeps its real column only
        let mut kept = 0;
        for (j, (l, _, _)) in chosen.iter().enumerate() {
            for part in 0..if l.im != 0.0 { 2 } else { 1 } {
                let from = (2 * j + part) * n;
                x.copy_within(from..from + n, kept * n);
                kept += 1;
            }
        }
        sub.v.truncate(n * (dim + kept));
        Ok(sub.take_tail())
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

/// `y` as `len` zeros, in the space it already holds where it suffices.
fn zeroed(y: &mut Vec<f64>, len: usize) {
    y.clear();
    y.resize(len, 0.0);
}

fn dotr(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normc(v: &[c64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}
