//! Sparse LDLᵀ of a complex *symmetric* matrix (Z = Zᵀ, not Hermitian) on a fixed [`Pattern`], for the
//! frequency sweeps: the dynamic stiffness Z(ω) = K + iωC − ω²M + Σ k*_e(ω) of a drive train is complex
//! symmetric, and an LDLᵀ of it costs a fraction of a pivoting LU (no row pattern search, half the storage).
//!
//! The ordering is faer's approximate minimum degree on the pattern; the elimination tree, the column counts
//! and the up-looking numeric factorisation follow T. A. Davis's LDL (ACM TOMS 31(4), 2005), with complex
//! arithmetic and no conjugation; the row patterns of L are found once, in the symbolic phase, so a numeric
//! factorisation is arithmetic only. There is no pivoting: [`SymmetricLdlt::solve_checked`] returns the
//! backward error ‖Zx − b‖∞/(‖Z‖∞‖x‖∞ + ‖b‖∞) of every solve (an a-priori bound from the growth of
//! |L|·|D|·|L|ᵀ when that is small enough, else measured from the residual), [`SymmetricLdlt::refine`] does one
//! step of iterative refinement, and the caller falls back to the pivoting LU when a pivot is zero or the
//! backward error misses its tolerance.

use super::Pattern;
use crate::error::ComputeError;
use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::amd;

mod lanes;

pub use lanes::{LANES, Lane, LdltLanes};

const NONE: usize = usize::MAX;

/// |Re z| + |Im z|: a norm within a factor √2 of |z| without the cost of `hypot`.
fn abs1(z: c64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// 1/d = d̄/|d|², or `None` when that is not a finite non-zero number (a zero, non-finite or, at |d| beyond
/// 1e154 or below 1e-154, unrepresentable pivot: the caller then takes the pivoting LU).
///
/// Why: the factorisation divides every entry of a column of L by its pivot and the solve every unknown;
/// one real division per pivot and multiplications instead cost a quarter of the divisions (a sweep's
/// factorisation and solve of a chain are chains of dependent operations, whose divisions were their slowest).
fn inverse(d: c64) -> Option<c64> {
    let s = 1.0 / d.norm_sqr();
    let inv = c64::new(d.re * s, -d.im * s);
    (s.is_finite() && s > 0.0 && inv.re.is_finite() && inv.im.is_finite()).then_some(inv)
}

/// The a-priori bound of the backward error of a factorisation and solve whose rows of L have at most `row_max`
/// entries, with growth max_k (|L|·|D|·|L|ᵀ)_kk = `growth` for a matrix of ‖Z‖∞ = `norm` [-] (∞ when not
/// finite).
///
/// |Z − L·D·Lᵀ| ≤ γ·|L|·|D|·|L|ᵀ (Higham, *Accuracy and Stability of Numerical Algorithms*, Thm 9.3, for any
/// LDLᵀ without pivoting), and each entry of |L|·|D|·|L|ᵀ is at most √(g_k·g_j) ≤ max g by Cauchy–Schwarz; the
/// triangular solves add errors of the same form. γ = c·w·ε with w the longest row of the factor and a factor 8
/// for complex arithmetic and the solves, times the row length of the filled matrix.
fn growth_bound(s: &Symbolic, row_max: usize, growth: f64, norm: f64) -> f64 {
    let w = (row_max + 2) as f64;
    let bound = 8.0 * w * (w + s.col_max as f64) * f64::EPSILON * growth / norm;
    if bound.is_finite() { bound } else { f64::INFINITY }
}

/// Symbolic analysis shared by the threads: ordering, the structure of L and of each step of the factorisation.
#[derive(Debug)]
struct Symbolic {
    n: usize,
    /// `perm[k]`: the original index of the k-th pivot.
    perm: Vec<usize>,
    /// `perm_inv[i]`: the pivot position of original index i.
    perm_inv: Vec<usize>,
    /// Column pointers of the strictly lower factor L (length n + 1).
    l_ptr: Vec<usize>,
    /// The longest column of L [-].
    col_max: usize,
    /// The positions (p, q) of each pair of mirrored off-diagonal entries (i, j) and (j, i), p < q: what the
    /// symmetry check compares (half the entries, none of the diagonal).
    mirror: Vec<(usize, usize)>,
    /// Row indices of L, column by column (fixed by the pattern).
    l_idx: Vec<usize>,
    /// Per pivot k, `a_ptr[k]..a_ptr[k + 1]` indexes `(a_pos, a_row)`: the values of the upper part of
    /// column k of P·Z·Pᵀ (position in the value array, pivot row ≤ k).
    a_ptr: Vec<usize>,
    a_pos: Vec<usize>,
    a_row: Vec<usize>,
    /// Per pivot k, `r_ptr[k]..r_ptr[k + 1]` indexes `(r_col, r_pos)`: the pattern of row k of L in
    /// topological order (column i, position of l_ki in L).
    r_ptr: Vec<usize>,
    r_col: Vec<usize>,
    r_pos: Vec<usize>,
}

/// A complex-symmetric sparse LDLᵀ with its symbolic analysis done once (shared between threads by
/// [`SymmetricLdlt::share_symbolic`]) and its numeric storage reused between factorisations.
#[derive(Debug)]
pub struct SymmetricLdlt {
    pattern: Pattern,
    symbolic: std::sync::Arc<Symbolic>,
    l_val: Vec<c64>,
    d: Vec<c64>,
    /// 1/d of each pivot ([`inverse`]).
    d_inv: Vec<c64>,
    y: Vec<c64>,
    work: Vec<c64>,
    residual: Vec<c64>,
    /// ‖Z‖∞ of the factored matrix, and its values (for the backward error).
    norm: f64,
    /// A bound of the backward error of the factorisation and the solve from the growth of L·D·Lᵀ (∞ when
    /// the growth is too large for the bound to be useful; then the residual is computed).
    bound: f64,
    /// max_k (|L|·|D|·|L|ᵀ)_kk of the factorisation, and the longest row of L [as Z, -].
    growth: f64,
    row_max: usize,
    values: Vec<c64>,
    factored: bool,
}

impl SymmetricLdlt {
    /// Symbolic analysis of `pattern`, or `None` when the pattern is not structurally symmetric (then only
    /// the LU applies).
    pub fn new(pattern: &Pattern) -> Result<Option<Self>, ComputeError> {
        let n = pattern.n();
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let mut mirror = Vec::with_capacity(pattern.nnz().saturating_sub(n) / 2);
        for j in 0..n {
            for p in cp[j]..cp[j + 1] {
                match pattern.position(j, ri[p]) {
                    Some(q) if p < q => mirror.push((p, q)),
                    Some(_) => {}
                    None => return Ok(None),
                }
            }
        }
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        if n > 0 {
            let sym = pattern.symbolic();
            let mut buf = MemBuffer::new(amd::order_scratch::<usize>(n, pattern.nnz()));
            amd::order(&mut perm, &mut perm_inv, sym.as_ref(), amd::Control::default(), MemStack::new(&mut buf))
                .map_err(|e| ComputeError::failed("LDLᵀ ordering (AMD)", format!("{e:?}")))?;
        }
        // elimination tree and column counts of L (Davis's ldl_symbolic)
        let mut parent = vec![NONE; n];
        let mut flag = vec![NONE; n];
        let mut lnz = vec![0usize; n];
        for k in 0..n {
            flag[k] = k;
            let kk = perm[k];
            for &r in &ri[cp[kk]..cp[kk + 1]] {
                let mut i = perm_inv[r];
                if i < k {
                    while flag[i] != k {
                        if parent[i] == NONE {
                            parent[i] = k;
                        }
                        lnz[i] += 1;
                        flag[i] = k;
                        i = parent[i];
                    }
                }
            }
        }
        let mut l_ptr = Vec::with_capacity(n + 1);
        l_ptr.push(0);
        for k in 0..n {
            l_ptr.push(l_ptr[k] + lnz[k]);
        }
        // the structure of the up-looking factorisation, once: the scattered values of each column and the
        // topologically ordered pattern of each row of L (Davis's ldl_numeric without the arithmetic)
        let (mut a_ptr, mut a_pos, mut a_row) = (vec![0], Vec::new(), Vec::new());
        let (mut r_ptr, mut r_col, mut r_pos) = (vec![0], Vec::new(), Vec::new());
        let mut l_idx = vec![0; l_ptr[n]];
        let mut stack = vec![0usize; n];
        flag.iter_mut().for_each(|f| *f = NONE);
        lnz.iter_mut().for_each(|c| *c = 0);
        for k in 0..n {
            let mut top = n;
            flag[k] = k;
            let kk = perm[k];
            for p in cp[kk]..cp[kk + 1] {
                let mut i = perm_inv[ri[p]];
                if i <= k {
                    a_pos.push(p);
                    a_row.push(i);
                    let mut len = 0;
                    while flag[i] != k {
                        stack[len] = i;
                        len += 1;
                        flag[i] = k;
                        i = parent[i];
                    }
                    while len > 0 {
                        top -= 1;
                        len -= 1;
                        stack[top] = stack[len];
                    }
                }
            }
            a_ptr.push(a_pos.len());
            for &i in &stack[top..n] {
                let pos = l_ptr[i] + lnz[i];
                l_idx[pos] = k;
                lnz[i] += 1;
                r_col.push(i);
                r_pos.push(pos);
            }
            r_ptr.push(r_col.len());
        }
        let symbolic = std::sync::Arc::new(Symbolic {
            n,
            perm,
            perm_inv,
            col_max: lnz.iter().copied().max().unwrap_or(0),
            l_ptr,
            mirror,
            l_idx,
            a_ptr,
            a_pos,
            a_row,
            r_ptr,
            r_col,
            r_pos,
        });
        Ok(Some(Self::with_symbolic(pattern, symbolic)))
    }

    fn with_symbolic(pattern: &Pattern, symbolic: std::sync::Arc<Symbolic>) -> Self {
        let n = symbolic.n;
        let nnz_l = symbolic.l_ptr[n];
        Self {
            pattern: pattern.clone(),
            l_val: vec![c64::new(0.0, 0.0); nnz_l],
            d: vec![c64::new(0.0, 0.0); n],
            d_inv: vec![c64::new(0.0, 0.0); n],
            y: vec![c64::new(0.0, 0.0); n],
            work: vec![c64::new(0.0, 0.0); n],
            residual: vec![c64::new(0.0, 0.0); n],
            norm: 0.0,
            bound: f64::INFINITY,
            growth: f64::INFINITY,
            row_max: 0,
            values: vec![c64::new(0.0, 0.0); pattern.nnz()],
            factored: false,
            symbolic,
        }
    }

    /// A factorisation object sharing this one's symbolic analysis (for another thread).
    pub fn share_symbolic(&self) -> Self {
        Self::with_symbolic(&self.pattern, self.symbolic.clone())
    }

    /// Whether `values` on the pattern are exactly symmetric (Z = Zᵀ).
    pub fn is_symmetric(&self, values: &[c64]) -> bool {
        self.symbolic.mirror.iter().all(|&(p, q)| values[p] == values[q])
    }

    /// Numeric factorisation Z = P·L·D·Lᵀ·Pᵀ of the symmetric matrix with `values` on the pattern. Fails on a
    /// zero, non-finite or unrepresentably small or large pivot (|d| beyond 1e154 or below 1e-154; the caller
    /// then uses the pivoting LU).
    pub fn factor(&mut self, values: &[c64]) -> Result<(), ComputeError> {
        self.factored = false;
        let s = &*self.symbolic;
        let cp = self.pattern.col_ptr();
        let zero = c64::new(0.0, 0.0);
        // ‖Z‖∞ (= ‖Z‖₁ for a symmetric matrix) by columns
        self.norm =
            (0..s.n).map(|j| values[cp[j]..cp[j + 1]].iter().map(|v| abs1(*v)).sum::<f64>()).fold(0.0, f64::max);
        self.values.copy_from_slice(values);
        let (mut growth, mut row_max) = (0.0f64, 0usize);
        for k in 0..s.n {
            for q in s.a_ptr[k]..s.a_ptr[k + 1] {
                self.y[s.a_row[q]] += values[s.a_pos[q]];
            }
            let mut dk = self.y[k];
            self.y[k] = zero;
            // growth: row k of |L|·|D|·|L|ᵀ on its diagonal, Σ_i |l_ki|²·|d_i| + |d_k|
            let mut grow = 0.0;
            row_max = row_max.max(s.r_ptr[k + 1] - s.r_ptr[k]);
            for t in s.r_ptr[k]..s.r_ptr[k + 1] {
                let (i, pos) = (s.r_col[t], s.r_pos[t]);
                let yi = self.y[i];
                self.y[i] = zero;
                // the entries of column i above row k, in rows < k
                for p in s.l_ptr[i]..pos {
                    let r = s.l_idx[p];
                    self.y[r] -= self.l_val[p] * yi;
                }
                let lki = yi * self.d_inv[i];
                dk -= lki * yi;
                grow += lki.norm_sqr() * abs1(self.d[i]);
                self.l_val[pos] = lki;
            }
            let Some(inv) = inverse(dk) else {
                // the work row must start at zero for the next factorisation
                self.y.iter_mut().for_each(|v| *v = zero);
                return Err(ComputeError::Singular {
                    context: "sparse LDLᵀ".into(),
                    detail: format!("pivot {k} is {dk}"),
                });
            };
            self.d[k] = dk;
            self.d_inv[k] = inv;
            growth = growth.max(grow + abs1(dk));
        }
        self.bound = growth_bound(s, row_max, growth, self.norm);
        (self.growth, self.row_max) = (growth, row_max);
        self.factored = true;
        Ok(())
    }

    /// The last factorisation's pivots with a negative real part, the growth max_k (|L|·|D|·|L|ᵀ)_kk [as Z] and
    /// the longest row of L [-]; `None` before a successful factorisation or when a pivot has an imaginary part.
    ///
    /// For a real symmetric matrix (imaginary parts zero, which the arithmetic keeps exactly zero) the count is its
    /// number of negative eigenvalues (Sylvester's law of inertia, D being congruent to it) for a matrix within
    /// |E| ≤ γ·|L|·|D|·|L|ᵀ of it, γ ≈ (row length)·ε (Higham, *Accuracy and Stability*, Thm 9.3).
    pub fn negative_pivots(&self) -> Option<(usize, f64, usize)> {
        if !self.factored || self.d.iter().any(|d| d.im != 0.0) {
            return None;
        }
        Some((self.d.iter().filter(|d| d.re < 0.0).count(), self.growth, self.row_max))
    }

    /// Solve Z·x = b in place (b is overwritten by x) and return the backward error
    /// ‖Zx − b‖∞/(‖Z‖∞‖x‖∞ + ‖b‖∞) [-] (∞ when x is not finite): measured from the residual, or, when the
    /// factorisation's a-priori growth bound is at most `skip_below`, that bound itself.
    pub fn solve_checked(&mut self, b: &mut [c64], skip_below: f64) -> Result<f64, ComputeError> {
        if !self.factored {
            return Err(ComputeError::failed("sparse LDLᵀ", "solve before a successful factorisation"));
        }
        let s = &*self.symbolic;
        let x = &mut self.work;
        for k in 0..s.n {
            x[k] = b[s.perm[k]];
        }
        for j in 0..s.n {
            let xj = x[j];
            for p in s.l_ptr[j]..s.l_ptr[j + 1] {
                x[s.l_idx[p]] -= self.l_val[p] * xj;
            }
        }
        for j in 0..s.n {
            x[j] *= self.d_inv[j];
        }
        for j in (0..s.n).rev() {
            let mut xj = x[j];
            for p in s.l_ptr[j]..s.l_ptr[j + 1] {
                xj -= self.l_val[p] * x[s.l_idx[p]];
            }
            x[j] = xj;
        }
        if self.bound <= skip_below {
            for k in 0..s.n {
                b[s.perm[k]] = x[k];
            }
            if x.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
                return Ok(self.bound);
            }
            return Ok(f64::INFINITY);
        }
        // residual r = b − Z·x, in the original ordering, with x still in the pivot ordering
        let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
        let r = &mut self.residual;
        r.copy_from_slice(b);
        let bnorm = b.iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        // `max` passes over a NaN, so finiteness is tested apart (a solution of NaNs has a finite residual norm)
        let (mut xnorm, mut finite) = (0.0f64, true);
        for j in 0..s.n {
            let xj = x[s.perm_inv[j]];
            xnorm = xnorm.max(abs1(xj));
            finite &= xj.re.is_finite() && xj.im.is_finite();
            for p in cp[j]..cp[j + 1] {
                r[ri[p]] -= self.values[p] * xj;
            }
        }
        for k in 0..s.n {
            b[s.perm[k]] = x[k];
        }
        let rnorm = r.iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        let denom = self.norm * xnorm + bnorm;
        if !(finite && rnorm.is_finite() && xnorm.is_finite()) || denom == 0.0 {
            return Ok(f64::INFINITY);
        }
        Ok(rnorm / denom)
    }
}

impl SymmetricLdlt {
    /// One step of iterative refinement of the solution `x` of Z·x = `b` with the current factors:
    /// x ← x + Z⁻¹(b − Z·x). Returns the backward error of the refined x, measured from its residual [-].
    pub fn refine(&mut self, b: &[c64], x: &mut [c64]) -> Result<f64, ComputeError> {
        let n = self.symbolic.n;
        let mut r = b.to_vec();
        {
            let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
            for j in 0..n {
                for p in cp[j]..cp[j + 1] {
                    r[ri[p]] -= self.values[p] * x[j];
                }
            }
        }
        self.solve_checked(&mut r, 0.0)?;
        let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
        for (xi, ri) in x.iter_mut().zip(&r) {
            *xi += *ri;
        }
        // the backward error of the refined x
        let mut res = b.to_vec();
        for j in 0..n {
            for p in cp[j]..cp[j + 1] {
                res[ri[p]] -= self.values[p] * x[j];
            }
        }
        let rnorm = res.iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        let xnorm = x.iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        let bnorm = b.iter().map(|v| abs1(*v)).fold(0.0, f64::max);
        let be = rnorm / (self.norm * xnorm + bnorm);
        let finite = x.iter().all(|v| v.re.is_finite() && v.im.is_finite());
        Ok(if finite && be.is_finite() { be } else { f64::INFINITY })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A complex symmetric tree (a trunk with branches) against a dense solve: the backward error is at
    /// rounding level and Z·x reproduces b.
    /// A tree of 8 nodes (trunk 0-1-2-3-4, branches 1-5-6 and 3-7): its pattern and its dynamic stiffness at ω =
    /// `w`, springs 1e3·(1 + e) with damping 2 on edge e and masses 1 + i on node i.
    pub(super) fn tree(w: f64) -> (Pattern, Vec<c64>) {
        let edges = [(0, 1), (1, 2), (2, 3), (3, 4), (1, 5), (5, 6), (3, 7)];
        let n = 8;
        let pattern = Pattern::new(n, edges.iter().flat_map(|&(a, b)| [(a, b), (b, a)]));
        let mut z = vec![c64::new(0.0, 0.0); pattern.nnz()];
        for (e, &(a, b)) in edges.iter().enumerate() {
            let k = c64::new(1.0e3 * (1.0 + e as f64), w * 2.0);
            for (i, j, s) in [(a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)] {
                z[pattern.position(i, j).unwrap()] += k * s;
            }
        }
        for i in 0..n {
            z[pattern.position(i, i).unwrap()] -= c64::new(w * w * (1.0 + i as f64), 0.0);
        }
        (pattern, z)
    }

    #[test]
    fn ldlt_solves_a_complex_symmetric_tree() {
        let (pattern, z) = tree(3.0);
        let n = pattern.n();
        let mut f = SymmetricLdlt::new(&pattern).unwrap().unwrap();
        assert!(f.is_symmetric(&z));
        f.factor(&z).unwrap();
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0 + i as f64, -(i as f64))).collect();
        let mut x = b.clone();
        let be = f.solve_checked(&mut x, 0.0).unwrap();
        assert!(f.bound < 1e-12, "growth bound {}", f.bound);
        assert!(be < 1e-14, "backward error {be}");
        let mut zx = vec![c64::new(0.0, 0.0); n];
        pattern.mul_add(&z, &x, &mut zx);
        for i in 0..n {
            assert!((zx[i] - b[i]).norm() <= 1e-10 * b[i].norm().max(1.0), "row {i}: {} vs {}", zx[i], b[i]);
        }
    }

    #[test]
    fn negative_pivots_count_the_eigenvalues_of_a_free_free_chain_below_the_shift() {
        // K − cI of the free–free chain (unit springs and inertias) has the eigenvalues 2 − 2cos(jπ/N) − c,
        // j = 0 … N − 1 (Strang, Computational Science and Engineering (2007), §1.5): Sylvester's law of inertia
        // makes the negative pivots of any LDLᵀ of it the number of those below c
        let n = 50;
        let pattern = Pattern::new(n, (0..n - 1).flat_map(|i| [(i, i + 1), (i + 1, i)]));
        let mut ldlt = SymmetricLdlt::new(&pattern).unwrap().unwrap();
        for c in [1e-3, 0.1, 0.77, 1.5, 2.9, 3.999] {
            let mut a = vec![c64::new(0.0, 0.0); pattern.nnz()];
            for i in 0..n {
                let springs = if i == 0 || i == n - 1 { 1.0 } else { 2.0 };
                a[pattern.position(i, i).unwrap()] = c64::new(springs - c, 0.0);
                if i + 1 < n {
                    a[pattern.position(i, i + 1).unwrap()] = c64::new(-1.0, 0.0);
                    a[pattern.position(i + 1, i).unwrap()] = c64::new(-1.0, 0.0);
                }
            }
            ldlt.factor(&a).unwrap();
            let want = (0..n).filter(|&j| 2.0 - 2.0 * (j as f64 * std::f64::consts::PI / n as f64).cos() < c).count();
            assert_eq!(ldlt.negative_pivots().unwrap().0, want, "c = {c}");
        }
    }

    /// `max` passes over a NaN: a right-hand side with one makes a solution of NaNs whose residual norm, taken
    /// with `max`, is finite; the backward error must still be ∞ (then the caller takes the LU, which fails).
    #[test]
    fn a_solution_with_a_nan_is_never_accepted() {
        let (pattern, z) = tree(3.0);
        let n = pattern.n();
        let mut f = SymmetricLdlt::new(&pattern).unwrap().unwrap();
        f.factor(&z).unwrap();
        let mut b: Vec<c64> = (0..n).map(|i| c64::new(1.0 + i as f64, 0.0)).collect();
        b[3] = c64::new(f64::NAN, 0.0);
        for skip in [0.0, 1.0] {
            let mut x = b.clone();
            let be = f.solve_checked(&mut x, skip).unwrap();
            assert!(be.is_infinite(), "skip {skip}: backward error {be}");
        }
        let mut x = vec![c64::new(0.0, 0.0); n];
        assert!(f.refine(&b, &mut x).unwrap().is_infinite());
    }

    #[test]
    fn ldlt_refuses_an_unsymmetric_pattern() {
        let pattern = Pattern::new(3, [(0, 1), (1, 2), (2, 1)]);
        assert!(SymmetricLdlt::new(&pattern).unwrap().is_none());
    }
}
