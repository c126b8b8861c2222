//! Eigenpairs of the quadratic eigenproblem Q(λ)·x = (λ²M + λC + K)·x = 0 nearest a real shift σ.
//!
//! The first-order (descriptor) form B·ż = A·z with z = [x; ẋ], A = [[0, I], [−K, −C]], B = diag(I, M) is
//! shift-inverted: S = (A − σB)⁻¹B has eigenvalues μ = 1/(λ − σ). Applying S needs only solves with the
//! n × n matrix Q(σ) = K + σC + σ²M:
//!
//! ```text
//! y₁ = −Q(σ)⁻¹ (M z₂ + (C + σM) z₁),   y₂ = z₁ + σ y₁
//! ```
//!
//! - dense (n ≤ [`DENSE_LIMIT`]): S is formed from a dense LU of Q(σ), balanced, and fully decomposed;
//! - sparse: Arnoldi with full reorthogonalisation on S (velocities scaled by |σ| so both halves have the same
//!   size), extended until the wanted Ritz values converge.
//!
//! Every returned pair is polished by nonlinear inverse iteration (Ruhe 1973) with a sparse complex LU of
//! Q(λ): Q(λ_k)u = Q'(λ_k)x_k, λ_{k+1} = λ_k − (x_kᴴx_k)/(x_kᴴu), which converges quadratically, and its
//! relative residual ‖Q(λ)x‖/(‖K‖_F‖x‖) is returned.
//!
//! References: Tisseur & Meerbergen (2001), "The quadratic eigenvalue problem", SIAM Review 43;
//! Ruhe (1973), "Algorithms for the nonlinear eigenvalue problem", SIAM J. Numer. Anal. 10.

use super::{Pattern, SparseLdltReal, SparseLuReal, ZSolver, dense};
use crate::error::ComputeError;
use faer::prelude::*;
use faer::{Mat, c64};

/// Largest n (DOFs) solved densely [-].
pub const DENSE_LIMIT: usize = 200;

/// An eigenpair of the quadratic problem.
#[derive(Debug, Clone)]
pub struct QepPair {
    /// Eigenvalue λ [1/s].
    pub value: c64,
    /// Eigenvector (unit 2-norm).
    pub vector: Vec<c64>,
    /// ‖Q(λ)x‖₂/(‖K‖_F‖x‖₂) [-].
    pub residual: f64,
}

/// Pairs from the projection are polished by nonlinear inverse iteration only above this relative residual:
/// 1 % of the modal analysis' default tolerance (1e-10), so that results do not sit at its edge [-].
pub const POLISH_ABOVE: f64 = 1e-12;

/// The matrices of the problem, as values on one pattern.
pub struct Qep<'a> {
    /// Shared pattern.
    pub pattern: &'a Pattern,
    /// Stiffness values.
    pub k: &'a [f64],
    /// Damping values.
    pub c: &'a [f64],
    /// Mass values.
    pub m: &'a [f64],
}

impl Qep<'_> {
    /// Eigenpairs nearest σ (< 0, not an eigenvalue): at least `pairs` complex-conjugate pairs (one of each
    /// pair, Im λ > 0, is returned) and every real eigenvalue at least as near σ as the farthest of them.
    /// With `pairs ≥ n` all eigenvalues are returned.
    pub fn nearest(&self, sigma: f64, pairs: usize) -> Result<Vec<QepPair>, ComputeError> {
        let n = self.pattern.n();
        let raw = if n <= DENSE_LIMIT { self.dense_all(sigma)? } else { self.arnoldi(sigma, pairs)? };
        let (out, _) = select(raw, sigma, pairs, 1e-6 * sigma.abs());
        let mut lu = ZSolver::new(self.pattern)?;
        let mut polished = Vec::with_capacity(out.len());
        for (l, x, z) in out {
            if z {
                let x = self.polish_zero(sigma, x);
                let residual = self.residual(l, &x);
                polished.push(QepPair { value: l, vector: x, residual });
            } else {
                polished.push(self.polish(&mut lu, l, x)?);
            }
        }
        Ok(polished)
    }

    /// [`Qep::nearest`] by the projection onto the undamped modes `start` ([`Qep::nearest_projected`]), the
    /// Arnoldi route when that does not settle. Only pairs whose residual exceeds [`POLISH_ABOVE`] are
    /// polished (a complex factorisation of Q(λ) per step, [`ZSolver`]); the others keep the projection's pair
    /// and its residual.
    pub fn nearest_from(
        &self,
        sigma: f64,
        pairs: usize,
        start: &[&[f64]],
        precondition: &super::Precondition<'_>,
    ) -> Result<Vec<QepPair>, ComputeError> {
        let found = self.nearest_projected(sigma, pairs, start, precondition)?;
        let Some(found) = found else {
            return self.nearest(sigma, pairs);
        };
        let mut lu: Option<ZSolver> = None;
        let mut out = Vec::with_capacity(found.len());
        for p in found {
            if p.residual <= POLISH_ABOVE {
                out.push(p);
                continue;
            }
            if p.value.norm() == 0.0 {
                let x = self.polish_zero(sigma, p.vector);
                let residual = self.residual(p.value, &x);
                out.push(QepPair { value: p.value, vector: x, residual });
                continue;
            }
            let lu = match &mut lu {
                Some(lu) => lu,
                None => lu.insert(ZSolver::new(self.pattern)?),
            };
            out.push(self.polish(lu, p.value, p.vector)?);
        }
        Ok(out)
    }

    /// A rigid-body (λ = 0) vector, unit 2-norm, cleaned by inverse iteration with K + τM, τ = 10⁻³σ².
    ///
    /// Why: the first-order form leaves K·x at its own rounding, which with end inertias of 1e-6 kg·m² on a
    /// stiff shaft sits at the residual tolerance; Q(λ) is not usable at λ = 0 (K is singular). K + τM keeps
    /// the rigid-body direction and damps every flexible one by τ/(ω_j² + τ) ≤ 10⁻³/(1/16) per step (σ is a
    /// quarter of the first flexible frequency). A failed factorisation keeps the vector as it came.
    fn polish_zero(&self, sigma: f64, x: Vec<c64>) -> Vec<c64> {
        let normalise = |x: Vec<c64>| {
            let nx = normc(&x);
            x.into_iter().map(|v| v / nx).collect::<Vec<c64>>()
        };
        // K + τM is real and positive definite: one real LDLᵀ (no fill on a tree), the real and imaginary
        // parts solved apart
        let tau = 1e-3 * sigma * sigma;
        let values: Vec<f64> = self.k.iter().zip(self.m).map(|(k, m)| k + tau * m).collect();
        let factored = SparseLdltReal::new(self.pattern).and_then(|mut l| l.factor(&values).map(|()| l));
        let Ok(mut ldlt) = factored else {
            return normalise(x);
        };
        let n = x.len();
        let mut best = normalise(x);
        let mut best_residual = self.residual(c64::new(0.0, 0.0), &best);
        let mut current = best.clone();
        for _ in 0..4 {
            let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
            let (cr, ci): (Vec<f64>, Vec<f64>) = current.iter().map(|v| (v.re, v.im)).unzip();
            self.pattern.mul_add(self.m, &cr, &mut re);
            self.pattern.mul_add(self.m, &ci, &mut im);
            if ldlt.solve_in_place(&mut re).is_err() || ldlt.solve_in_place(&mut im).is_err() {
                break;
            }
            current = normalise(re.into_iter().zip(im).map(|(a, b)| c64::new(a, b)).collect());
            let r = self.residual(c64::new(0.0, 0.0), &current);
            if r < best_residual {
                best_residual = r;
                best = current.clone();
            }
        }
        best
    }

    /// All eigenvalues by the dense shift-inverted first-order form.
    fn dense_all(&self, sigma: f64) -> Result<Vec<(c64, Vec<c64>)>, ComputeError> {
        let (kd, cd, md) =
            (self.pattern.to_dense(self.k), self.pattern.to_dense(self.c), self.pattern.to_dense(self.m));
        dense_shift_invert(&kd, &cd, &md, sigma)
    }
}

/// All eigenpairs of the dense QEP (λ²M + λC + K)x = 0 by its shift-inverted first-order form, balanced: the
/// eigenvalues nearest σ get the smallest relative errors.
pub(crate) fn dense_shift_invert(
    kd: &Mat<f64>,
    cd: &Mat<f64>,
    md: &Mat<f64>,
    sigma: f64,
) -> Result<Vec<(c64, Vec<c64>)>, ComputeError> {
    {
        let n = kd.nrows();
        let qd = Mat::<f64>::from_fn(n, n, |i, j| kd[(i, j)] + sigma * cd[(i, j)] + sigma * sigma * md[(i, j)]);
        let lu = qd.partial_piv_lu();
        let csd = Mat::<f64>::from_fn(n, n, |i, j| cd[(i, j)] + sigma * md[(i, j)]);
        let s11 = -lu.solve(&csd);
        let s12 = -lu.solve(md);
        if !(s11.norm_max().is_finite() && s12.norm_max().is_finite()) {
            return Err(ComputeError::Singular {
                context: "damped modes: Q(σ) = K + σC + σ²M".into(),
                detail: format!("σ = {sigma:e} is an eigenvalue or the model is singular"),
            });
        }
        let mut s = Mat::<f64>::zeros(2 * n, 2 * n);
        for j in 0..n {
            for i in 0..n {
                s[(i, j)] = s11[(i, j)];
                s[(i, n + j)] = s12[(i, j)];
                s[(n + i, j)] = sigma * s11[(i, j)] + if i == j { 1.0 } else { 0.0 };
                s[(n + i, n + j)] = sigma * s12[(i, j)];
            }
        }
        let (sb, d) = dense::balance(&s);
        let eig = sb.eigen().map_err(|e| ComputeError::failed("damped modes: dense eigensolver", format!("{e:?}")))?;
        let mut out = Vec::with_capacity(2 * n);
        let values: Vec<c64> = (0..2 * n).map(|i| eig.S()[i]).collect();
        for (mu, u) in values.iter().zip(eigenvectors(&sb, &values, eig.U())) {
            if mu.norm() == 0.0 {
                continue;
            }
            let lam = c64::new(sigma, 0.0) + c64::new(1.0, 0.0) / mu;
            let x: Vec<c64> = (0..n).map(|r| u[r] * d[r]).collect();
            out.push((lam, x));
        }
        Ok(out)
    }
}

/// The eigenvectors of `a` (columns of `u`, eigenvalues `s`), each scaled to a largest entry of 1; a column that
/// is not an eigenvector (relative residual ‖Au − μu‖/(‖A‖‖u‖) above 1e-10, or not finite) is replaced by two
/// steps of inverse iteration on A − μ̃I (μ̃ = μ moved by 1e-12 relative) from a random start.
///
/// Why: faer's eigenvectors come from back substitution on the triangular Schur factor, which divides by
/// differences of eigenvalues; a repeated eigenvalue (equal branches of a tree, undamped or equally damped) makes
/// them overflow (entries of 1e150 and ∞ seen with 29 copies). Inverse iteration gives a vector of the
/// eigenspace instead, a different one for each copy since each starts from its own random vector. The
/// residuals of all columns cost one matrix product, a small part of the eigen-decomposition itself.
fn eigenvectors(a: &Mat<f64>, s: &[c64], u: faer::MatRef<'_, c64>) -> Vec<Vec<c64>> {
    let m = a.nrows();
    let anorm = a.norm_max().max(f64::MIN_POSITIVE) * m as f64;
    let zero = c64::new(0.0, 0.0);
    let mut v = Mat::<c64>::zeros(m, m);
    let mut good = vec![false; m];
    for j in 0..m {
        let big = (0..m).map(|i| u[(i, j)].norm()).fold(0.0f64, f64::max);
        if big.is_finite() && big > 0.0 {
            (0..m).for_each(|i| v[(i, j)] = u[(i, j)] / big);
            good[j] = true;
        }
    }
    let ac = Mat::<c64>::from_fn(m, m, |i, j| c64::new(a[(i, j)], 0.0));
    let mut av = Mat::<c64>::zeros(m, m);
    faer::linalg::matmul::matmul(
        av.as_mut(),
        faer::Accum::Replace,
        ac.as_ref(),
        v.as_ref(),
        c64::new(1.0, 0.0),
        Par::Seq,
    );
    let mut rng = dense::XorShift::new(0x4f1b_bcdc_bfa5_3e0b);
    (0..m)
        .map(|j| {
            let norm = (0..m).map(|i| v[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            let r = (0..m).map(|i| (av[(i, j)] - s[j] * v[(i, j)]).norm_sqr()).sum::<f64>().sqrt();
            if good[j] && r <= 1e-10 * anorm * norm {
                return (0..m).map(|i| v[(i, j)]).collect();
            }
            let shift = s[j] * (1.0 + 1e-12);
            let lu = Mat::<c64>::from_fn(m, m, |i, k| ac[(i, k)] - if i == k { shift } else { zero }).partial_piv_lu();
            let mut y = Mat::<c64>::from_fn(m, 1, |_, _| c64::new(rng.next_f64(), rng.next_f64()));
            for _ in 0..2 {
                y = lu.solve(&y);
                let big = (0..m).map(|i| y[(i, 0)].norm()).fold(0.0f64, f64::max);
                if !(big.is_finite() && big > 0.0) {
                    break;
                }
                y = Mat::<c64>::from_fn(m, 1, |i, _| y[(i, 0)] / big);
            }
            (0..m).map(|i| y[(i, 0)]).collect()
        })
        .collect()
}

impl Qep<'_> {
    /// Arnoldi on S for the eigenvalues nearest σ.
    fn arnoldi(&self, sigma: f64, pairs: usize) -> Result<Vec<(c64, Vec<c64>)>, ComputeError> {
        let n = self.pattern.n();
        let dim = 2 * n;
        let q: Vec<f64> =
            (0..self.k.len()).map(|p| self.k[p] + sigma * self.c[p] + sigma * sigma * self.m[p]).collect();
        let cs: Vec<f64> = (0..self.c.len()).map(|p| self.c[p] + sigma * self.m[p]).collect();
        let mut lu = SparseLuReal::new(self.pattern)?;
        lu.factor(&q)?;
        let vs = sigma.abs().max(1e-300); // velocity scale
        let apply = |z: &[f64], lu: &mut SparseLuReal| -> Result<Vec<f64>, ComputeError> {
            let (z1, z2) = z.split_at(n);
            let z2s: Vec<f64> = z2.iter().map(|v| v * vs).collect();
            let mut rhs = vec![0.0; n];
            self.pattern.mul_add(self.m, &z2s, &mut rhs);
            self.pattern.mul_add(&cs, z1, &mut rhs);
            lu.solve_in_place(&mut rhs)?;
            let mut y = vec![0.0; dim];
            for i in 0..n {
                let y1 = -rhs[i];
                y[i] = y1;
                y[n + i] = (z1[i] + sigma * y1) / vs;
            }
            Ok(y)
        };
        let mut rng = dense::XorShift::new(0x5851_f42d_4c95_7f2d);
        let max_steps = dim;
        let mut basis: Vec<Vec<f64>> = Vec::new();
        let mut h: Vec<Vec<f64>> = Vec::new(); // h[j] = column j (length j + 2)
        let mut v = rng.vector(dim);
        normalise(&mut v);
        let tol = 1e-12;
        let want = 2 * pairs + 4;
        let mut check_at = (2 * want + 20).min(max_steps);
        loop {
            basis.push(v.clone());
            let j = basis.len() - 1;
            let mut w = apply(&v, &mut lu)?;
            let mut col = vec![0.0; j + 2];
            for _ in 0..2 {
                for (i, b) in basis.iter().enumerate() {
                    let hij = dotr(b, &w);
                    col[i] += hij;
                    w.iter_mut().zip(b).for_each(|(wi, bi)| *wi -= hij * bi);
                }
            }
            let beta = dotr(&w, &w).sqrt();
            col[j + 1] = beta;
            h.push(col);
            let steps = basis.len();
            let scale = h.iter().flat_map(|c| c.iter()).fold(0.0f64, |s, x| s.max(x.abs()));
            let breakdown = beta <= 1e-14 * scale;
            if steps >= check_at || steps == max_steps || breakdown {
                let hm = Mat::<f64>::from_fn(steps, steps, |r, c| if r < h[c].len() { h[c][r] } else { 0.0 });
                let (hb, d) = dense::balance(&hm);
                let eig = hb
                    .eigen()
                    .map_err(|e| ComputeError::failed("Arnoldi: Hessenberg eigensolver", format!("{e:?}")))?;
                let mut idx: Vec<usize> = (0..steps).collect();
                idx.sort_by(|&a, &b| eig.S()[b].norm().total_cmp(&eig.S()[a].norm()));
                // wanted: largest |μ| until `pairs` pairs with Im μ ≠ 0 are collected (each pair twice), then
                // everything of the same modulus, so that no conjugate pair is split at the cut
                let mut pair_count = 0usize;
                let mut cut = 0.0f64;
                for &i in &idx {
                    let mu = eig.S()[i];
                    cut = mu.norm();
                    if mu.im.abs() > 1e-10 * mu.norm() {
                        pair_count += 1;
                    }
                    if pair_count >= 2 * pairs {
                        break;
                    }
                }
                let chosen: Vec<usize> =
                    idx.iter().copied().filter(|&i| eig.S()[i].norm() >= cut * (1.0 - 1e-9)).collect();
                let mut all_ok = pair_count >= 2 * pairs || steps == max_steps;
                let mut vecs = Vec::with_capacity(chosen.len());
                for &i in &chosen {
                    let mu = eig.S()[i];
                    let sv: Vec<c64> = (0..steps).map(|r| eig.U()[(r, i)] * d[r]).collect();
                    let snorm: f64 = sv.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
                    let est = beta * sv[steps - 1].norm() / snorm;
                    if est > tol * mu.norm() && !breakdown {
                        all_ok = false;
                    }
                    vecs.push((mu, sv));
                }
                if all_ok || breakdown && steps == max_steps {
                    let mut out = Vec::with_capacity(vecs.len());
                    for (mu, sv) in vecs {
                        let lam = c64::new(sigma, 0.0) + c64::new(1.0, 0.0) / mu;
                        let mut x = vec![c64::new(0.0, 0.0); n];
                        for (r, b) in basis.iter().enumerate() {
                            for i in 0..n {
                                x[i] += sv[r] * b[i];
                            }
                        }
                        out.push((lam, x));
                    }
                    return Ok(out);
                }
                check_at = (steps + 10 + steps / 4).min(max_steps);
            }
            if breakdown {
                let mut fresh = rng.vector(dim);
                for _ in 0..2 {
                    for b in &basis {
                        let hh = dotr(b, &fresh);
                        fresh.iter_mut().zip(b).for_each(|(f, bi)| *f -= hh * bi);
                    }
                }
                normalise(&mut fresh);
                if let Some(last) = h.last_mut() {
                    last[j + 1] = 0.0;
                }
                v = fresh;
            } else {
                v = w.iter().map(|x| x / beta).collect();
            }
        }
    }

    /// Nonlinear inverse iteration from an approximate pair; returns the polished pair with its residual.
    pub fn polish(&self, lu: &mut ZSolver, lambda: c64, x: Vec<c64>) -> Result<QepPair, ComputeError> {
        let n = self.pattern.n();
        let mut lam = lambda;
        let mut x = x;
        let nx = normc(&x);
        x.iter_mut().for_each(|v| *v /= nx);
        if self.residual(lam, &x) <= 1e-14 {
            return Ok(QepPair { value: lam, residual: self.residual(lam, &x), vector: x });
        }
        let mut qv = vec![c64::new(0.0, 0.0); self.k.len()];
        for _it in 0..4 {
            for p in 0..qv.len() {
                qv[p] = lam * lam * self.m[p] + lam * self.c[p] + self.k[p];
            }
            // rhs = Q'(λ)x = (2λM + C)x
            let dq: Vec<c64> = (0..qv.len()).map(|p| lam * 2.0 * self.m[p] + self.c[p]).collect();
            let mut u = vec![c64::new(0.0, 0.0); n];
            self.pattern.mul_add(&dq, &x, &mut u);
            if lu.solve(&qv, &mut u).is_err() {
                break; // Q(λ) singular to working precision: λ is an eigenvalue
            }
            let xu: c64 = x.iter().zip(&u).map(|(a, b)| a.conj() * b).sum();
            if xu.norm() == 0.0 || !xu.re.is_finite() {
                break;
            }
            let step = c64::new(1.0, 0.0) / xu;
            let nu = normc(&u);
            let new_x: Vec<c64> = u.iter().map(|v| v / nu).collect();
            let new_lam = lam - step;
            if !(new_lam.re.is_finite() && new_lam.im.is_finite()) {
                break;
            }
            let converged = step.norm() <= 1e-15 * new_lam.norm().max(1e-300);
            lam = new_lam;
            x = new_x;
            if converged {
                break;
            }
        }
        // keep the representative with Im ≥ 0 and fix the phase so the largest component is real positive
        if lam.im < 0.0 {
            lam = lam.conj();
            x.iter_mut().for_each(|v| *v = v.conj());
        }
        let residual = self.residual(lam, &x);
        Ok(QepPair { value: lam, vector: x, residual })
    }

    /// ‖Q(λ)x‖₂/(‖K‖_F‖x‖₂).
    pub fn residual(&self, lam: c64, x: &[c64]) -> f64 {
        // Q(λ)'s entries formed on the fly (no n-sized copy of the values per pair)
        let (col_ptr, row_idx) = (self.pattern.col_ptr(), self.pattern.row_idx());
        let mut r = vec![c64::new(0.0, 0.0); x.len()];
        for (j, &xj) in x[..self.pattern.n()].iter().enumerate() {
            for p in col_ptr[j]..col_ptr[j + 1] {
                r[row_idx[p]] += (lam * lam * self.m[p] + lam * self.c[p] + self.k[p]) * xj;
            }
        }
        normc(&r) / (self.pattern.frobenius(self.k).max(f64::MIN_POSITIVE) * normc(x))
    }
}

fn dotr(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn normalise(v: &mut [f64]) {
    let s = dotr(v, v).sqrt();
    v.iter_mut().for_each(|x| *x /= s);
}

fn normc(v: &[c64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// The eigenvalues nearest σ as reported: each value within `zero` of 0 as the rigid-body zero (flag `true`; a
/// defective double zero splits by ~√ε), a value with |Im λ| ≤ 1e-9|λ| as real, one of each conjugate pair
/// (Im λ > 0); then, nearest σ first, at least `pairs` pairs and every real value at least as near σ as the
/// farthest of them. Returns them with the number of pairs found.
pub(crate) fn select(
    raw: Vec<(c64, Vec<c64>)>,
    sigma: f64,
    pairs: usize,
    zero: f64,
) -> (Vec<(c64, Vec<c64>, bool)>, usize) {
    let mut reps: Vec<(c64, Vec<c64>, bool)> = Vec::new();
    for (l, x) in raw {
        if l.norm() <= zero {
            reps.push((c64::new(0.0, 0.0), x, true));
        } else if l.im.abs() <= 1e-9 * l.norm() {
            reps.push((c64::new(l.re, 0.0), x, false));
        } else if l.im > 0.0 {
            reps.push((l, x, false));
        }
    }
    reps.sort_by(|a, b| (a.0 - sigma).norm().total_cmp(&(b.0 - sigma).norm()));
    let mut out = Vec::new();
    let mut found = 0;
    let mut radius = f64::INFINITY;
    for (l, x, z) in reps {
        let d = (l - sigma).norm();
        if found >= pairs && d > radius * (1.0 + 1e-9) {
            break;
        }
        if l.im != 0.0 {
            found += 1;
            if found == pairs {
                radius = d;
            }
        }
        out.push((l, x, z));
    }
    (out, found)
}
