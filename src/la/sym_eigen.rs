//! Lowest eigenpairs of the symmetric pencil K·x = λ·M·x (K positive semi-definite, M positive definite).
//!
//! Both paths work on the shift-inverted operator (K + σM)⁻¹M, σ > 0, whose largest eigenvalues
//! μ = 1/(λ + σ) are the lowest λ — including rigid-body modes (λ = 0), with no singular factorisation, after a
//! symmetric diagonal scaling by M (unit inertia on every DOF):
//! - dense (n ≤ [`DENSE_LIMIT`]): Cholesky K + σM = LLᵀ, then the symmetric eigenproblem of L⁻¹ M L⁻ᵀ; pairs
//!   far above σ come from the standard form of the Cholesky of M instead;
//! - sparse: Lanczos with full M-reorthogonalisation on the sparse Cholesky of K + σM, thick-restarted when its
//!   basis reaches three times the wanted vectors (memory O(n·k)), until the wanted Ritz pairs converge; the
//!   inertia of K − cM then checks that no copy of a repeated eigenvalue is missing.
//!
//! Both factorisations hold the assembled K + σM, whose k_ii = Σ k_e is rounded; when the caller gives the
//! elements' K·x ([`Elementwise`]), every shift-inverted solve is corrected to it by conjugate gradients that
//! the factorisation preconditions (`Shifted::solve`), so the operator is the elements' one.
//!
//! σ is a fifth of the lowest non-zero eigenvalue, estimated by short Lanczos probes (the scale of the
//! spectrum, not of one DOF's k_ii/m_ii). Every flexible pair that an a posteriori bound from its element
//! residual does not show to be the elements' eigenpair already (`Accuracy`) is then refined by Newton steps
//! on the pencil whose residual is built from the caller's element forces ([`Elementwise`]): the assembled K
//! is rounded (k_ii = Σ k_e), which with stiffnesses over many decades moves the softest eigenvalues by up to
//! 1e-2 relative; the refined ones keep the elements' relative accuracy.
//!
//! Every returned pair is M-normalised, its eigenvalue is the Rayleigh quotient of its vector, and its relative
//! residual ‖Kx − λMx‖₂/(‖K‖_F‖x‖₂) is returned with it. That definition is kept on purpose: it does not change
//! when K or M is scaled (units), it is never below the standard normwise backward error
//! ‖Kx − λMx‖/((‖K‖ + |λ|‖M‖)‖x‖) (so it is the stricter of the two when |λ|‖M‖ ≫ ‖K‖, as with a 10⁹ kg·m² end
//! mass), and its rounding floor stays at a few ε for any spread: the residual's own rounding is ε(|K||x| +
//! |λ||M||x|) ≤ 2ε|K||x| entry by entry for an eigenvector, and ‖|K||x|‖ ≤ ‖K‖_F‖x‖.
//!
//! References: Parlett, *The Symmetric Eigenvalue Problem* (1998), ch. 4 (Rayleigh-quotient iteration) and
//! 13; Olsen, Jørgensen & Simons (1990), Chem. Phys. Lett. 169 (the correction step); Sleijpen & van der Vorst
//! (1996), "A Jacobi–Davidson iteration method", SIAM J. Matrix Anal. Appl. 17; Ericsson & Ruhe (1980), "The
//! spectral transformation Lanczos method", Math. Comp. 35; Higham & Higham (1998), "Structured backward error
//! and condition of generalized eigenvalue problems", SIAM J. Matrix Anal. Appl. 20.

use super::{Pattern, SparseLdltReal, SparseLuReal, dense};
use crate::error::ComputeError;
use faer::{Mat, Par, Side};
use rayon::prelude::*;

mod inertia;

/// Largest dimension solved densely [-].
pub const DENSE_LIMIT: usize = 400;

/// xᵀKx/2 of a vector, computed without cancellation by the caller (element by element) \[J\].
/// `Sync`: the pairs are checked and refined on several threads.
pub type Energy<'a> = dyn Fn(&[f64]) -> f64 + Sync + 'a;

/// K·x of a vector, summed element by element by the caller (no rounding of k_ii = Σ k_e) [N·m]; `Sync` as
/// [`Energy`].
pub type Apply<'a> = dyn Fn(&[f64]) -> Vec<f64> + Sync + 'a;

/// K as the caller's elements see it: what the assembled values lose to rounding is kept here.
pub struct Elementwise<'a> {
    /// ½xᵀKx \[J\].
    pub energy: &'a Energy<'a>,
    /// K·x [N·m].
    pub apply: &'a Apply<'a>,
    /// How many rigid-body modes the train has (0 grounded, 1 free) [-]: the σ probes then skip that many of
    /// their smallest Ritz values, whatever their rounding.
    pub rigid_modes: usize,
}

/// An eigenpair of K·x = λ·M·x.
#[derive(Debug, Clone)]
pub struct SymPair {
    /// λ = ω² [rad²/s²].
    pub value: f64,
    /// M-normalised eigenvector.
    pub vector: Vec<f64>,
    /// ‖Kx − λMx‖₂ / (‖K‖_F ‖x‖₂) [-].
    pub residual: f64,
}

/// Rigid-body pairs are refined only above this relative residual, and a refined pair may end anywhere below
/// it: 1 % of the modal analysis' default tolerance (1e-10), so that results do not sit at its edge [-].
pub const REFINE_ABOVE: f64 = 1e-12;

/// The `count` lowest eigenpairs (all of them when `count ≥ n`), ascending.
///
/// `k`, `m` are values on `pattern`. `elements` computes xᵀKx and Kx element by element if available: the
/// eigenvalues (Rayleigh quotients), the residuals and the refinement then use it, and the low modes keep the
/// elements' relative accuracy; otherwise the assembled values are used.
pub fn lowest(
    pattern: &Pattern,
    k: &[f64],
    m: &[f64],
    count: usize,
    elements: Option<&Elementwise<'_>>,
) -> Result<Vec<SymPair>, ComputeError> {
    Ok(lowest_with_extra(pattern, k, m, count, 0, elements)?.0)
}

/// [`lowest`], and besides the `count` checked pairs the vectors of the next `extra` Ritz pairs as they come
/// (not converged to the tolerance, not refined): a trial subspace for the damped modes, at no extra solve.
pub fn lowest_with_extra(
    pattern: &Pattern,
    k: &[f64],
    m: &[f64],
    count: usize,
    extra: usize,
    elements: Option<&Elementwise<'_>>,
) -> Result<(Vec<SymPair>, Vec<Vec<f64>>), ComputeError> {
    let n = pattern.n();
    let count = count.min(n);
    let extra = extra.min(n - count);
    if count == 0 {
        return Ok((Vec::new(), Vec::new()));
    }
    // Symmetric diagonal scaling by M (K_s = DKD, M_s = DMD, D = diag(m_ii)^-1/2, x = Dy): the same eigenvalues,
    // but every DOF gets unit inertia, so the LU's pivoting compares like with like, a random start vector has
    // M-weight on light and heavy DOFs alike, and the orthogonalisations are not dominated by the heaviest.
    let d = inverse_sqrt_diagonal(pattern, m);
    let (ks, ms) = (scale(pattern, k, &d), scale(pattern, m, &d));
    let sigma = spectral_shift(pattern, &ks, &ms, count, elements.map_or(0, |e| e.rigid_modes))?;
    let dd = &d;
    let scaled_apply = elements.map(|e| {
        move |y: &[f64]| -> Vec<f64> {
            let x: Vec<f64> = y.iter().zip(dd).map(|(yi, di)| yi * di).collect();
            (e.apply)(&x).iter().zip(dd).map(|(fi, di)| fi * di).collect()
        }
    });
    let shifted = Shifted { pattern, k: &ks, m: &ms, elements: scaled_apply.as_ref().map(|f| f as &Apply<'_>) };
    // when Ritz vectors beyond `count` are wanted anyway, the first of them converged too: the highest
    // returned pair then has a computed upper neighbour, so that `Accuracy` can bound it like the others
    let neighbour = usize::from(n > DENSE_LIMIT && extra > 0 && elements.is_some());
    let (scaled, operator) = if n <= DENSE_LIMIT {
        (dense_lowest(&shifted, sigma, count + extra)?, None)
    } else {
        let (pairs, operator) = lanczos_lowest(&shifted, sigma, count + neighbour, extra - neighbour, None)?;
        (pairs.into_iter().map(|p| p.vector).collect(), Some(operator))
    };
    // the Lanczos operator's own shift and Cholesky, and whether its solves were corrected: what tells which pairs
    // are already the elements' (`Accuracy`)
    let accuracy = match (operator, elements) {
        (Some(Operator { sigma: s, solver: ShiftedSolver::Cholesky(llt, _), corrected }), Some(_)) => {
            Some(Accuracy { shifted: &shifted, d: &d, s, llt, corrected })
        }
        _ => None,
    };
    let mut vectors: Vec<Vec<f64>> =
        scaled.into_par_iter().map(|y| y.iter().zip(&d).map(|(yi, di)| yi * di).collect()).collect();
    let mut extras = vectors.split_off((count + neighbour).min(vectors.len()));
    let pencil = Pencil { pattern, k, m, elements, knorm: pattern.frobenius(k).max(f64::MIN_POSITIVE) };
    let mut pairs: Vec<SymPair> = vectors.into_par_iter().map(|x| pencil.pair(x)).collect();
    pairs.sort_by(|a, b| a.value.total_cmp(&b.value));
    pencil.refine(&mut pairs, sigma, accuracy.as_ref(), neighbour)?;
    pairs.sort_by(|a, b| a.value.total_cmp(&b.value));
    if pairs.len() > count {
        // the neighbour is still the first extra vector (M-normalised, as it came)
        extras.insert(0, pairs.pop().expect("count + 1 pairs").vector);
    }
    orthogonalise_clusters(&pencil, &mut pairs, sigma);
    Ok((pairs, extras))
}

/// K, M and what is needed to turn a vector into a checked pair.
struct Pencil<'a, 'e> {
    pattern: &'a Pattern,
    k: &'a [f64],
    m: &'a [f64],
    elements: Option<&'a Elementwise<'e>>,
    /// ‖K‖_F [N·m/rad].
    knorm: f64,
}

impl Pencil<'_, '_> {
    /// The pair of vector `x`: M-normalised, its eigenvalue the Rayleigh quotient (from the element energies when
    /// available: it is then accurate to the square of the vector's error even when xᵀKx is much smaller than
    /// |x|ᵀ|K||x|), and its relative residual.
    fn pair(&self, mut x: Vec<f64>) -> SymPair {
        let mx = matvec(self.pattern, self.m, &x);
        let s = 1.0 / dot(&x, &mx).sqrt();
        x.iter_mut().for_each(|v| *v *= s);
        let xkx = match self.elements {
            Some(e) => 2.0 * (e.energy)(&x),
            None => dot(&x, &matvec(self.pattern, self.k, &x)),
        };
        let value = xkx.max(0.0);
        let r = self.residual_vector(value, &x);
        SymPair { value, residual: norm(&r) / (self.knorm * norm(&x)), vector: x }
    }

    /// K·x, element by element when the caller provides it.
    fn apply(&self, x: &[f64]) -> Vec<f64> {
        match self.elements {
            Some(e) => (e.apply)(x),
            None => matvec(self.pattern, self.k, x),
        }
    }

    /// Kx − λMx.
    fn residual_vector(&self, value: f64, x: &[f64]) -> Vec<f64> {
        let kx = self.apply(x);
        let mx = matvec(self.pattern, self.m, x);
        kx.iter().zip(&mx).map(|(a, b)| a - value * b).collect()
    }

    /// Newton refinement (Olsen's correction, the Jacobi–Davidson correction equation solved with the LU of the
    /// assembled K − λM) of every flexible pair that `accuracy` does not find settled already (see
    /// [`Accuracy`]; all of them on the dense path), and of rigid-body pairs above [`REFINE_ABOVE`].
    ///
    /// Why: the assembled K is rounded (k_ii = Σ k_e to ε·max k_e), and with stiffnesses over many decades its
    /// lowest eigenvalues can differ from the elements' by 1e-2 relative although every normwise residual is
    /// at rounding level. The correction t ⊥_M x solves (K − λM)t = −r approximately with the assembled LU,
    /// but r = Kx − λMx is built from element forces: the fixed point is the elements' eigenpair, reached
    /// linearly at the rate of the assembled matrix's relative error (≪ 1 for separated eigenvalues). With an
    /// exact LU the step is one Rayleigh-quotient iteration, so it also repairs pairs that the shift-inverted
    /// solves left above the tolerance (their residual is bounded by the LU's backward error, ≤ 2ε|K||x|
    /// entry by entry, whatever the spread).
    ///
    /// Guards: a refined pair must keep most of its M-weight along its starting vector (no drift onto a
    /// neighbour), is M-orthogonalised against the lower, already refined pairs of its cluster (and, when it
    /// misses the tolerance, the rigid-body-like ones), stops when the correction grows (no convergence), and
    /// replaces the start only if its residual is not worse.
    ///
    /// Threads: the rigid-body pairs first, in order; then the flexible pairs in groups that a deflation can
    /// join, each group in order on one thread, the groups in parallel. Every pair's result depends only on
    /// its own group and the rigid-body pairs, so it is the same bits for any thread count.
    ///
    /// The highest `neighbours` pairs are only the others' neighbours (not returned): never refined.
    fn refine(
        &self,
        pairs: &mut [SymPair],
        sigma: f64,
        accuracy: Option<&Accuracy<'_>>,
        neighbours: usize,
    ) -> Result<(), ComputeError> {
        let count = pairs.len();
        let rigid: Vec<bool> = pairs.iter().map(|p| p.value <= 1e-8 * sigma).collect();
        // flexible pairs that are already the elements' eigenpairs (see `Accuracy`): no Newton step
        let settled: Vec<bool> = {
            let view: &[SymPair] = pairs;
            (0..count)
                .into_par_iter()
                .map(|i| i + neighbours >= count || (!rigid[i] && accuracy.is_some_and(|a| a.settled(self, view, i))))
                .collect()
        };
        // deflation set of pair i (see `refine_one`), among the candidates `among`, with their current values
        let deflate = |view: &[SymPair], i: usize, among: &mut dyn Iterator<Item = usize>| -> Vec<usize> {
            among
                .filter(|&j| {
                    let (vi, vj) = (view[i].value, view[j].value);
                    j < i
                        && ((vj - vi).abs() <= 1e-3 * vi.abs().max(vj.abs()).max(sigma)
                            || (view[i].residual > REFINE_ABOVE && vj <= 1e-8 * vi))
                })
                .collect()
        };
        // rigid-body pairs first, in order: every flexible pair may be deflated against them
        let mut shifts = None;
        for i in (0..count).filter(|&i| rigid[i]) {
            if pairs[i].residual <= REFINE_ABOVE {
                continue;
            }
            let d = deflate(pairs, i, &mut (0..i));
            let lu = shifts_of(&mut shifts, self.pattern)?;
            pairs[i] = self.refine_one(lu, &pairs[i], d.iter().map(|&j| pairs[j].vector.as_slice()), sigma);
        }
        // flexible pairs in groups that a deflation can join (clusters of nearly equal values, and a pair that
        // misses the tolerance with the rigid-body-like pairs below it), by their starting values: a group is
        // refined in order on one thread, the groups in parallel; a pair reads only its own group's pairs and
        // the finished rigid-body ones, so the result does not depend on the thread count
        let flexible: Vec<usize> = (0..count).filter(|&i| !rigid[i]).collect();
        let mut root: Vec<usize> = (0..count).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        for &i in &flexible {
            for j in deflate(pairs, i, &mut flexible.iter().copied()) {
                let (a, b) = (find(&mut root, i), find(&mut root, j));
                root[a.max(b)] = a.min(b);
            }
        }
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut slot = vec![usize::MAX; count];
        for &i in &flexible {
            let r = find(&mut root, i);
            if slot[r] == usize::MAX {
                slot[r] = groups.len();
                groups.push(Vec::new());
            }
            groups[slot[r]].push(i);
        }
        groups.retain(|g| g.iter().any(|&i| !settled[i]));
        let view: &[SymPair] = pairs;
        let refined: Vec<Vec<(usize, SymPair)>> = groups
            .par_iter()
            .map_init(
                || None,
                |shifts: &mut Option<Shifts<'_>>, group| -> Result<Vec<(usize, SymPair)>, ComputeError> {
                    let mut current: Vec<(usize, SymPair)> = Vec::with_capacity(group.len());
                    for &i in group {
                        if settled[i] {
                            current.push((i, view[i].clone()));
                            continue;
                        }
                        // the group's pairs as refined so far, the finished rigid-body ones
                        let at = |j: usize| current.iter().find(|(c, _)| *c == j).map_or(&view[j], |(_, p)| p);
                        let candidates = (0..i).filter(|&j| rigid[j] || current.iter().any(|(c, _)| *c == j));
                        let (vi, ri) = (view[i].value, view[i].residual);
                        let vectors: Vec<&[f64]> = candidates
                            .filter(|&j| {
                                let vj = at(j).value;
                                (vj - vi).abs() <= 1e-3 * vi.abs().max(vj.abs()).max(sigma)
                                    || (ri > REFINE_ABOVE && vj <= 1e-8 * vi)
                            })
                            .map(|j| at(j).vector.as_slice())
                            .collect();
                        let lu = shifts_of(shifts, self.pattern)?;
                        let pair = self.refine_one(lu, &view[i], vectors.into_iter(), sigma);
                        current.push((i, pair));
                    }
                    Ok(current)
                },
            )
            .collect::<Result<_, _>>()?;
        for (i, pair) in refined.into_iter().flatten() {
            pairs[i] = pair;
        }
        Ok(())
    }

    /// One pair's Newton refinement from `start`, M-orthogonal to the `deflate` vectors at every step.
    ///
    /// The deflation: M-orthogonal to the lower pairs of its cluster (nearly equal eigenvalues), so that a
    /// cluster does not collapse onto one vector; a pair that misses the tolerance also to the rigid-body-like
    /// ones below it, so that the correction cannot pull a soft mode onto the rigid-body mode. Not to all lower
    /// pairs: their own small errors would leak into this one.
    fn refine_one<'v>(
        &self,
        lu: &mut Shifts<'_>,
        start: &SymPair,
        deflate: impl Iterator<Item = &'v [f64]>,
        sigma: f64,
    ) -> SymPair {
        let deflate: Vec<&[f64]> = deflate.collect();
        // the correction's M-norm at a pair measures that pair's error (x is M-normalised): keep the pair
        // with the shortest one, which also survives an iteration that wanders off before it stops
        let mut current = start.clone();
        let mut best = (start.clone(), f64::INFINITY);
        let mstart = matvec(self.pattern, self.m, &start.vector);
        // linear convergence at the assembled matrix's relative error: a few dozen steps at the very worst
        for _ in 0..60 {
            let Some(t) = self.correction(lu, &current, sigma) else { break };
            let step = dot(&t, &matvec(self.pattern, self.m, &t)).sqrt();
            if step < best.1 {
                best = (current.clone(), step);
            } else if step > 2.0 * best.1 {
                // a linear rate near 1 lets rounding lengthen a step a little: only a clear growth stops
                break;
            }
            let mut z: Vec<f64> = current.vector.iter().zip(&t).map(|(x, t)| x + t).collect();
            for xj in &deflate {
                let h = dot(&matvec(self.pattern, self.m, xj), &z);
                z.iter_mut().zip(xj.iter()).for_each(|(zi, xi)| *zi -= h * xi);
            }
            let candidate = self.pair(z);
            // still the same mode: most of its M-weight along the starting vector (the starting eigenvalues
            // can be too far off to tell neighbours apart, the vectors are not)
            let overlap = dot(&mstart, &candidate.vector).abs();
            if overlap < std::f64::consts::FRAC_1_SQRT_2 {
                break;
            }
            current = candidate;
            // below a few ε the vector no longer moves: the corrected pair is the answer
            if step <= 1e-14 {
                best = (current.clone(), step);
                break;
            }
        }
        if best.0.residual <= start.residual.max(REFINE_ABOVE) { best.0 } else { start.clone() }
    }

    /// Olsen's correction t = −A⁻¹r + εA⁻¹Mx with A = K − λM (assembled), ε such that xᵀMt = 0; `None` when no
    /// shift near λ gives a finite solve.
    fn correction(&self, lu: &mut Shifts<'_>, pair: &SymPair, sigma: f64) -> Option<Vec<f64>> {
        let (s, x) = (pair.value, &pair.vector);
        let r = self.residual_vector(s, x);
        let mx = matvec(self.pattern, self.m, x);
        // An exactly singular K − sM (s an eigenvalue of the assembled pencil to the last bit, or K itself for
        // a rigid-body mode) is moved just below s; the correction is insensitive to the shift to first order.
        for shift in [s, s - 1e-10 * s.abs().max(sigma), s - 1e-6 * s.abs().max(sigma)] {
            let values: Vec<f64> = self.k.iter().zip(self.m).map(|(kk, mm)| kk - shift * mm).collect();
            let Ok(which) = lu.factor(&values) else { continue };
            let mut a = r.clone();
            let mut b = mx.clone();
            if lu.solve_in_place(&which, &mut a).is_err() || lu.solve_in_place(&which, &mut b).is_err() {
                continue;
            }
            let (xma, xmb) = (dot(&mx, &a), dot(&mx, &b));
            if xmb == 0.0 || !xmb.is_finite() {
                continue;
            }
            let e = xma / xmb;
            let t: Vec<f64> = a.iter().zip(&b).map(|(ai, bi)| e * bi - ai).collect();
            if t.iter().all(|v| v.is_finite()) {
                return Some(t);
            }
        }
        None
    }
}

/// M-orthonormalise the vectors of each cluster of equal or nearly equal eigenvalues (neighbours within 1e-3
/// relative, as in [`Pencil::refine`]), lowest first, keeping a re-orthogonalised pair where its residual is no
/// worse than before (or than [`REFINE_ABOVE`]).
///
/// Why: the Newton refinement moves each copy of a repeated eigenvalue within the eigenspace (K − λM is singular
/// there), and a copy that keeps its starting vector is no longer orthogonal to the lower copies that moved:
/// 29 copies on a tree of equal branches came out with overlaps of 4e-4. Any M-orthonormal basis of the space
/// is as good an answer, and the mode shapes of a repeated frequency must be independent.
fn orthogonalise_clusters(pencil: &Pencil<'_, '_>, pairs: &mut [SymPair], sigma: f64) {
    let mut start = 0;
    while start < pairs.len() {
        let mut end = start + 1;
        while end < pairs.len() {
            let (a, b) = (pairs[end - 1].value, pairs[end].value);
            if (b - a).abs() > 1e-3 * a.abs().max(b.abs()).max(sigma) {
                break;
            }
            end += 1;
        }
        let mut products: Vec<Vec<f64>> = Vec::with_capacity(end - start);
        for i in start..end {
            if i > start {
                let mut z = pairs[i].vector.clone();
                for _ in 0..2 {
                    for (xj, mxj) in pairs[start..i].iter().map(|p| &p.vector).zip(&products) {
                        let h = dot(mxj, &z);
                        z.iter_mut().zip(xj).for_each(|(zi, xi)| *zi -= h * xi);
                    }
                }
                let candidate = pencil.pair(z);
                if candidate.residual <= pairs[i].residual.max(REFINE_ABOVE) {
                    pairs[i] = candidate;
                }
            }
            if end - start > 1 {
                products.push(matvec(pencil.pattern, pencil.m, &pairs[i].vector));
            }
        }
        start = end;
    }
}

/// The refinement's factorisations, built on first need (symbolic analysis once per thread's run).
fn shifts_of<'s, 'p>(
    slot: &'s mut Option<Shifts<'p>>,
    pattern: &'p Pattern,
) -> Result<&'s mut Shifts<'p>, ComputeError> {
    if slot.is_none() {
        *slot = Some(Shifts { ldlt: SparseLdltReal::new(pattern)?, lu: None, pattern });
    }
    Ok(slot.as_mut().expect("just built"))
}

/// Largest bound on a Lanczos pair's relative eigenvalue error at which it is taken without Newton steps [-].
/// The bound counts the vector's error only: the Rayleigh quotient's own rounding (a sum of n element energies,
/// a few ε·√n relative) is what the refinement moved converged eigenvalues by (≤ 6e-14 on free chains of 10⁴
/// and 10⁵ inertias, whose bounds were ≤ 2e-19), and the refinement does not remove it either.
pub const SETTLED_VALUE: f64 = 1e-14;

/// Largest bound on a Lanczos pair's vector error ‖x − u‖_M at which it is taken without Newton steps [-]:
/// eight digits of every mode shape, beyond any plot or table, and far below what moves an eigenvalue
/// (quadratically, [`SETTLED_VALUE`] is the binding bound for the frequencies).
pub const SETTLED_VECTOR: f64 = 1e-8;

/// What tells whether a Lanczos pair is already the elements' eigenpair: the operator's Cholesky P = K + sM of
/// the scaled assembled pencil, and whether its solves were corrected to the elements' K.
///
/// Why: the Newton refinement costs a sparse LDLᵀ of K − λM per step per pair, two steps for a converged pair
/// (one to move it by its error, one to see that it no longer moves), which on a free chain of 10⁶ inertias
/// was the largest part of the undamped modes (140 s), for eigenvalues that moved by ≤ 6e-14 (measured at 10⁵).
///
/// The argument. Let x be M-normalised, λ = xᵀKx its Rayleigh quotient (element energies), r = Kx − λMx
/// (element forces) and x = Σ c_j u_j in the elements' M-orthonormal eigenvectors (λ_j). Then
/// r = Σ c_j (λ_j − λ) M u_j, so u_jᵀr = c_j (λ_j − λ), and
/// - λ − λ_i = Σ_{j≠i} c_j² (λ_j − λ_i) / Σ c_j²: the error is quadratic in the vector's, and
///   |λ − λ_i| ≤ Σ_{j≠i} c_j² |λ_j − λ|;
/// - ‖x − c_i u_i‖²_M = Σ_{j≠i} c_j².
///
/// The other computed pairs x_j stand for their u_j: their terms are (x_jᵀr)²/|λ_j − λ| and
/// (x_jᵀr/(λ_j − λ))². What remains of r, r' = r − Σ_j (x_jᵀr) M x_j, lies along eigenvectors whose
/// eigenvalues are above the highest computed one λ_top (the Lanczos pairs are the lowest), where
/// (λ_j + s)/(λ_j − λ) ≤ G = (λ_top + s)/(λ_top − λ); with t = (K + sM)⁻¹r',
/// Σ c_j² |λ_j − λ| ≤ G·r'ᵀt and Σ c_j² ≤ G²·‖t‖²_M over them. The highest computed pair has no such bound
/// (its upper neighbour is unknown) and is refined, or, when extra Ritz vectors are wanted, is a converged
/// neighbour computed for the purpose and not returned; a near neighbour makes the computed terms large, so a
/// cluster is refined as before. t is the operator's own solve: the Cholesky of the assembled values when Lanczos found
/// them faithful (`Shifted::misrepresents`: they then differ from the elements' K + sM by no more than the
/// solve's rounding, ≤ 1e-4 relative, which is all the bound then loses), and corrected to the elements' K by
/// conjugate gradients (`Shifted::solve`) when Lanczos' solves were. A pair is settled when its residual is at
/// most [`REFINE_ABOVE`] and the bounds are below [`SETTLED_VALUE`]·λ and [`SETTLED_VECTOR`]; otherwise it is
/// refined exactly as before. Measured on a free chain of 10⁵ inertias: vector bounds 1.5e-11 … 2.2e-10, the
/// lengths of the first Newton steps they replace (1.4e-11 … 2.2e-10). Cost: one solve and a product with the
/// computed vectors per pair, against two factorisations and four solves.
struct Accuracy<'a> {
    /// The scaled pencil (D K D, D M D), with the elements' K·y.
    shifted: &'a Shifted<'a>,
    /// D = diag(m_ii)^-1/2.
    d: &'a [f64],
    /// The operator's shift [rad²/s²].
    s: f64,
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
    /// The solves were corrected to the elements' K.
    corrected: bool,
}

impl Accuracy<'_> {
    /// Whether flexible pair `i` of `pairs` (ascending) is the elements' eigenpair to [`SETTLED_VALUE`] and
    /// [`SETTLED_VECTOR`] (see the type's documentation).
    fn settled(&self, pencil: &Pencil<'_, '_>, pairs: &[SymPair], i: usize) -> bool {
        use faer::prelude::Solve;
        let pair = &pairs[i];
        if i + 1 >= pairs.len() || pair.residual > REFINE_ABOVE || pair.value.is_nan() || pair.value <= 0.0 {
            return false;
        }
        let (lambda, s) = (pair.value, self.s);
        let mut r = pencil.residual_vector(lambda, &pair.vector);
        // the computed pairs' components, directly: c_j (λ_j − λ) = x_jᵀr; r keeps the rest (r − M X h)
        let mut value_bound = 0.0;
        let mut vector_bound = 0.0;
        let mut xh = vec![0.0; r.len()];
        for other in pairs.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, p)| p) {
            let h = dot(&other.vector, &r);
            let gap = (other.value - lambda).abs();
            if gap.is_nan() || gap <= 0.0 {
                return false;
            }
            value_bound += h * h / gap;
            vector_bound += (h / gap) * (h / gap);
            xh.iter_mut().zip(&other.vector).for_each(|(y, x)| *y += h * x);
        }
        let mxh = matvec(pencil.pattern, pencil.m, &xh);
        r.iter_mut().zip(&mxh).for_each(|(ri, mi)| *ri -= mi);
        // the others lie above the highest computed value: G = (λ_top + s)/(λ_top − λ)
        let top = pairs[pairs.len() - 1].value;
        let g = (top + s) / (top - lambda);
        if !(g.is_finite() && g > 0.0) {
            return false;
        }
        let n = self.d.len();
        let rs: Vec<f64> = r.iter().zip(self.d).map(|(ri, di)| ri * di).collect();
        let mut precondition = |v: &mut [f64]| -> Result<(), ComputeError> {
            self.llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(v, n, 1));
            Ok(())
        };
        let mut t = rs.clone();
        let _ = precondition(&mut t);
        if self.corrected {
            match self.shifted.solve(s, &rs, t, &mut precondition) {
                Ok(z) => t = z,
                Err(_) => return false,
            }
        }
        value_bound += g * dot(&rs, &t).abs();
        vector_bound += g * g * dot(&t, &matvec(self.shifted.pattern, self.shifted.m, &t)).max(0.0);
        let vector_bound = vector_bound.sqrt();
        value_bound <= SETTLED_VALUE * lambda && vector_bound <= SETTLED_VECTOR
    }
}

/// Factorisations of K − sM for the refinement: the symmetric LDLᵀ (symbolic analysis once), the pivoting LU
/// (built on first need) when a pivot of the LDLᵀ fails.
struct Shifts<'p> {
    ldlt: SparseLdltReal,
    lu: Option<SparseLuReal>,
    pattern: &'p Pattern,
}

/// The factorisation that [`Shifts::factor`] produced.
enum Factored {
    Ldlt,
    Lu,
}

impl Shifts<'_> {
    fn factor(&mut self, values: &[f64]) -> Result<Factored, ComputeError> {
        if self.ldlt.factor(values).is_ok() {
            return Ok(Factored::Ldlt);
        }
        let lu = match &mut self.lu {
            Some(lu) => lu,
            None => self.lu.insert(SparseLuReal::new(self.pattern)?),
        };
        lu.factor(values)?;
        Ok(Factored::Lu)
    }

    fn solve_in_place(&mut self, which: &Factored, b: &mut [f64]) -> Result<(), ComputeError> {
        match (which, &mut self.lu) {
            (Factored::Lu, Some(lu)) => lu.solve_in_place(b),
            _ => self.ldlt.solve_in_place(b),
        }
    }
}

/// σ > 0 from the scale of the spectrum: a fifth of the lowest non-zero eigenvalue.
///
/// The shift-inverted operator's eigenvalues μ = 1/(λ + σ) carry an absolute error ε·max μ = ε/σ, a relative
/// error ε(λ + σ)/σ in λ: σ far below the lowest flexible λ (a 10⁹ kg·m² end mass makes min k_ii/m_ii tiny)
/// costs every flexible pair log₁₀(λ/σ) digits; σ far above it crowds the low μ together. Short Lanczos
/// probes estimate the lowest non-zero eigenvalue, starting from a diagonal guess, until σ settles.
///
/// The `rigid` smallest probe values are the rigid-body modes': their rounding is ε·κ(K + σM) relative to σ,
/// which on a free chain of 10⁶ inertias (κ ≈ 10¹²) was 1e-11, above the 1e-8·σ filter, and was read as the
/// lowest flexible eigenvalue (9.9e-7): σ came out 10⁵× too low and every later solve needed corrections.
fn spectral_shift(pattern: &Pattern, k: &[f64], m: &[f64], count: usize, rigid: usize) -> Result<f64, ComputeError> {
    let mut sigma = diagonal_shift(pattern, k, m);
    // the assembled values suffice for the scale of the spectrum
    let plain = Shifted { pattern, k, m, elements: None };
    for _ in 0..4 {
        let (probe, _) = lanczos_lowest(&plain, sigma, count.max(4).min(pattern.n()), 0, Some(20))?;
        let mut values: Vec<f64> = probe.iter().map(|p| p.value).collect();
        values.sort_by(f64::total_cmp);
        // rigid-body Ritz values are 0 to about ε·σ, and the known rigid-body modes are the smallest
        let first = values.iter().skip(rigid).copied().filter(|&v| v > 1e-8 * sigma).fold(f64::INFINITY, f64::min);
        if !first.is_finite() {
            break;
        }
        let next = 0.2 * first;
        let settled = (0.5..=2.0).contains(&(next / sigma));

        sigma = next;
        if settled {
            break;
        }
    }
    Ok(sigma)
}

/// D_i = 1/√m_ii (1 where m_ii is not positive: the Cholesky of M reports that later) [1/√(kg·m²)].
fn inverse_sqrt_diagonal(pattern: &Pattern, m: &[f64]) -> Vec<f64> {
    (0..pattern.n())
        .map(|i| pattern.position(i, i).map_or(0.0, |p| m[p]))
        .map(|mi| if mi > 0.0 && mi.is_finite() { 1.0 / mi.sqrt() } else { 1.0 })
        .collect()
}

/// Values of D·A·D on the pattern.
fn scale(pattern: &Pattern, a: &[f64], d: &[f64]) -> Vec<f64> {
    let mut out = a.to_vec();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    for j in 0..pattern.n() {
        for p in cp[j]..cp[j + 1] {
            out[p] *= d[ri[p]] * d[j];
        }
    }
    out
}

/// First guess of σ: of the order of the softest DOF's k_ii/m_ii.
fn diagonal_shift(pattern: &Pattern, k: &[f64], m: &[f64]) -> f64 {
    let mut s = f64::INFINITY;
    let mut kmax: f64 = 0.0;
    let mut mmax: f64 = 0.0;
    for i in 0..pattern.n() {
        if let Some(p) = pattern.position(i, i) {
            if k[p] > 0.0 && m[p] > 0.0 {
                s = s.min(k[p] / m[p]);
            }
            kmax = kmax.max(k[p].abs());
            mmax = mmax.max(m[p].abs());
        }
    }
    if s.is_finite() {
        1e-2 * s
    } else if kmax > 0.0 && mmax > 0.0 {
        kmax / mmax
    } else {
        1.0
    }
}

/// Vectors of the `count` lowest pairs, dense.
///
/// Shift-invert (the symmetric eigenproblem of Bᵀ(K + sM)⁻¹B, M = BBᵀ) resolves λ to a relative ε(λ + s)/s:
/// a pair is taken from a solve only where μ > 10⁻⁶·max μ (about ten digits). When the wanted pairs reach
/// higher than that, the standard form B⁻¹KB⁻ᵀ (LAPACK sygv's reduction, absolute error ε·λ_max) gives the
/// pairs above 10⁻⁶·λ_max, and the decades in between are sliced by shift-inverted solves at s = σ·10⁵,
/// σ·10¹⁰, … (overlapping windows). Every solve's list is complete and ascending, so a pair is taken by its
/// position. Whatever still misses the tolerance is refined afterwards on the original pencil.
fn dense_lowest(sh: &Shifted<'_>, sigma: f64, count: usize) -> Result<Vec<Vec<f64>>, ComputeError> {
    let kd = sh.pattern.to_dense(sh.k);
    let md = sh.pattern.to_dense(sh.m);
    let n = kd.nrows();
    let mut out: Vec<Option<Vec<f64>>> = vec![None; count];
    // K's rounding (k_ii = Σ k_e) makes K + sM indefinite when sM is below ε|K|: move s up until it is not
    let mut s = sigma;
    let mut factored = false;
    for _ in 0..8 {
        if shift_invert_fill(sh, &kd, &md, s, &mut out)? {
            factored = true;
            break;
        }
        s *= 1e3;
    }
    if !factored {
        return Err(ComputeError::Singular {
            context: "undamped modes: Cholesky of K + σM".into(),
            detail: format!(
                "not positive definite for σ up to {s:e} (K must be positive semi-definite and M positive definite)"
            ),
        });
    }
    if out.iter().all(Option::is_some) {
        return Ok(out.into_iter().flatten().collect());
    }
    let mllt = cholesky_of_m(&md)?;
    let lm = mllt.L();
    let evd = sandwich_eigen(lm, &kd)?;
    let mut ym = evd.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(lm.transpose(), ym.as_mut(), Par::Seq);
    let lmax = evd.S()[n - 1];
    let column = |j: usize| (0..n).map(|i| ym[(i, j)]).collect::<Vec<f64>>();
    for (j, slot) in out.iter_mut().enumerate() {
        if slot.is_none() && evd.S()[j] >= 1e-6 * lmax {
            *slot = Some(column(j));
        }
    }
    while out.iter().any(Option::is_none) && s < lmax {
        s *= 1e5;
        shift_invert_fill(sh, &kd, &md, s, &mut out)?;
    }
    for (j, slot) in out.iter_mut().enumerate() {
        if slot.is_none() {
            *slot = Some(column(j));
        }
    }
    Ok(out.into_iter().flatten().collect())
}

/// One shift-inverted dense solve at s: fills the empty slots (position j = j-th lowest λ) whose μ is above
/// 10⁻⁶·max μ. `Ok(false)` when K + sM is not numerically positive definite.
///
/// When [`Shifted::misrepresents`] finds the assembled K + sM off from the elements', W = (K + sM)⁻¹B comes from
/// its Cholesky corrected column by column to the elements' K by [`Shifted::solve`], and BᵀWu = μu gives
/// x = Wu (B = I for lumped inertias); otherwise L⁻¹ML⁻ᵀy = μy with the Cholesky LLᵀ, x = L⁻ᵀy.
fn shift_invert_fill(
    sh: &Shifted<'_>,
    kd: &Mat<f64>,
    md: &Mat<f64>,
    s: f64,
    out: &mut [Option<Vec<f64>>],
) -> Result<bool, ComputeError> {
    use faer::prelude::Solve;
    let n = kd.nrows();
    let a = Mat::<f64>::from_fn(n, n, |i, j| kd[(i, j)] + s * md[(i, j)]);
    let Ok(llt) = a.llt(Side::Lower) else { return Ok(false) };
    let mut precondition = |v: &mut [f64]| -> Result<(), ComputeError> {
        llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(v, n, 1));
        Ok(())
    };
    let (evd, x) = if sh.misrepresents(s, &mut precondition)? {
        // lumped inertias: M is the identity after the scaling, and so is B
        let lumped = (0..n).all(|j| (0..n).all(|i| i == j || md[(i, j)] == 0.0));
        let mllt = if lumped { None } else { Some(cholesky_of_m(md)?) };
        let b = mllt.as_ref().map(|c| c.L());
        let rhs = match b {
            Some(b) => b.to_owned(),
            None => Mat::<f64>::identity(n, n),
        };
        let mut w = rhs.clone();
        llt.solve_in_place(w.as_mut());
        for j in 0..n {
            let bj: Vec<f64> = (0..n).map(|i| rhs[(i, j)]).collect();
            let zj: Vec<f64> = (0..n).map(|i| w[(i, j)]).collect();
            let z = sh.solve(s, &bj, zj, &mut precondition)?;
            (0..n).for_each(|i| w[(i, j)] = z[i]);
        }
        let mut c = match b {
            Some(b) => b.transpose() * &w,
            None => w.clone(),
        };
        // (K + sM)⁻¹ is symmetric; the correction need not keep it so to the last bit
        for j in 0..n {
            for i in 0..j {
                let v = 0.5 * (c[(i, j)] + c[(j, i)]);
                c[(i, j)] = v;
                c[(j, i)] = v;
            }
        }
        let evd = c
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| ComputeError::failed("undamped modes: symmetric eigensolver", format!("{e:?}")))?;
        let x = &w * evd.U();
        (evd, x)
    } else {
        // the assembled values are faithful: L⁻¹ M L⁻ᵀ y = μy, x = L⁻ᵀy (half the work)
        let l = llt.L();
        let evd = sandwich_eigen(l, md)?;
        let mut x = evd.U().to_owned();
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), x.as_mut(), Par::Seq);
        (evd, x)
    };
    let mu_max = evd.S()[n - 1];
    if mu_max.is_nan() || mu_max <= 0.0 {
        return Ok(false);
    }
    // μ ascending → position j (j-th lowest λ) is index n − 1 − j
    for (j, slot) in out.iter_mut().enumerate() {
        let idx = n - 1 - j;
        if slot.is_none() && evd.S()[idx] > 1e-6 * mu_max {
            *slot = Some((0..n).map(|i| x[(i, idx)]).collect());
        }
    }
    Ok(true)
}

/// M = L_M L_Mᵀ.
fn cholesky_of_m(md: &Mat<f64>) -> Result<faer::linalg::solvers::Llt<f64>, ComputeError> {
    md.llt(Side::Lower).map_err(|e| ComputeError::Singular {
        context: "undamped modes: Cholesky of M".into(),
        detail: format!("{e:?} (M must be positive definite)"),
    })
}

/// Symmetric eigen-decomposition of L⁻¹ B L⁻ᵀ, eigenvalues ascending.
fn sandwich_eigen(
    l: faer::MatRef<'_, f64>,
    b: &Mat<f64>,
) -> Result<faer::linalg::solvers::SelfAdjointEigen<f64>, ComputeError> {
    let mut c = b.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut ct = c.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, ct.as_mut(), Par::Seq);
    ct.self_adjoint_eigen(Side::Lower)
        .map_err(|e| ComputeError::failed("undamped modes: symmetric eigensolver", format!("{e:?}")))
}

/// The scaled pencil as the shift-inverted solvers see it: the assembled values, which the factorisations use,
/// and the elements' K·y when the caller provides it, which defines the operator those factorisations only
/// precondition.
struct Shifted<'a> {
    pattern: &'a Pattern,
    k: &'a [f64],
    m: &'a [f64],
    elements: Option<&'a Apply<'a>>,
}

impl Shifted<'_> {
    /// (K + sM)·y, K element by element when available.
    fn times(&self, s: f64, y: &[f64]) -> Vec<f64> {
        let mut out = match self.elements {
            Some(apply) => apply(y),
            None => matvec(self.pattern, self.k, y),
        };
        let my = matvec(self.pattern, self.m, y);
        out.iter_mut().zip(&my).for_each(|(o, v)| *o += s * v);
        out
    }

    /// z = (K + sM)⁻¹b from `z0`, the solve with the assembled values by `precondition`.
    ///
    /// Why: the assembled K is rounded (k_ii = Σ k_e to ε·max k_e); with stiffnesses over many decades that is a
    /// grounding spring of ε·k_stiff at a soft spring's node, which can move the softest eigenvalues of the
    /// assembled pencil by a factor of two and mix them with the rigid-body mode. With the elements' K, conjugate
    /// gradients preconditioned by the assembled solve remove that error: the preconditioned operator is the
    /// identity plus a perturbation of low rank (the soft directions), so it converges in a few steps, and in
    /// one when the assembled values are exact. The recurrence residual drifts from the true one once the
    /// assembled error is large, so CG runs in rounds of three digits, each restarted from the true residual,
    /// until the correction is below 1e-15·‖z‖ or stops halving (the rounding floor). Measured: 1e-10 relative
    /// in chains whose neighbouring springs differ by 10⁵; the assembled solve alone is off by O(1) there.
    fn solve(
        &self,
        s: f64,
        b: &[f64],
        z0: Vec<f64>,
        precondition: &mut dyn FnMut(&mut [f64]) -> Result<(), ComputeError>,
    ) -> Result<Vec<f64>, ComputeError> {
        if self.elements.is_none() {
            return Ok(z0);
        }
        let mut z = z0;
        let mut last = f64::INFINITY;
        for _ in 0..8 {
            // the true residual: the recurrence's drifts from it once the assembled error is large
            let (r, y) = self.defect(s, b, &z, precondition)?;
            let size = norm(&y) / norm(&z);
            let progressing = size > 1e-15 && size < 0.5 * last;
            if !progressing {
                break;
            }
            last = size;
            let dz = self.cg(s, r, y, precondition)?;
            z.iter_mut().zip(&dz).for_each(|(zi, di)| *zi += di);
        }
        Ok(z)
    }

    /// The residual r = b − (K + sM)z and its assembled correction P⁻¹r.
    fn defect(
        &self,
        s: f64,
        b: &[f64],
        z: &[f64],
        precondition: &mut dyn FnMut(&mut [f64]) -> Result<(), ComputeError>,
    ) -> Result<(Vec<f64>, Vec<f64>), ComputeError> {
        let az = self.times(s, z);
        let r: Vec<f64> = b.iter().zip(&az).map(|(bi, ai)| bi - ai).collect();
        let mut y = r.clone();
        precondition(&mut y)?;
        Ok((r, y))
    }

    /// Whether the assembled values misrepresent the elements' K + sM: at two random vectors, the correction of
    /// the assembled solve by the elements' residual, P⁻¹(b − (K + sM)z), exceeds [`CORRECT_ABOVE`]·‖z‖ and
    /// either [`ROUNDING_MARGIN`] times the correction by the assembled residual, P⁻¹(b − (K_a + sM)z), or
    /// that correction exceeds [`ROUNDING_LIMIT`]·‖z‖. The latter is the solve's own rounding,
    /// ≈ ε·κ(K + sM), which the elements' residual shows as much: without the comparison a
    /// faithful but ill-conditioned pencil (a free chain of 10⁵ equal inertias, κ ≈ 10¹⁰) would count as
    /// misrepresented, and its solves would be corrected at up to five times their cost for nothing the
    /// Newton refinement does not do anyway. A misrepresented soft direction holds about 1/√n of a random
    /// vector and is then off by O(1), far above both. A model whose assembled values are faithful skips the
    /// corrections, which cost three solves and two products each.
    fn misrepresents(
        &self,
        s: f64,
        precondition: &mut dyn FnMut(&mut [f64]) -> Result<(), ComputeError>,
    ) -> Result<bool, ComputeError> {
        if self.elements.is_none() {
            return Ok(false);
        }
        let mut rng = dense::XorShift::new(0x2545_f491_4f6c_dd1d);
        for _ in 0..2 {
            let b = rng.vector(self.pattern.n());
            let mut z = b.clone();
            precondition(&mut z)?;
            let (_, y) = self.defect(s, &b, &z, precondition)?;
            // the solve's own rounding: the same correction with the assembled values
            let mut az = matvec(self.pattern, self.k, &z);
            let mz = matvec(self.pattern, self.m, &z);
            az.iter_mut().zip(&mz).for_each(|(a, m)| *a += s * m);
            let mut rounding: Vec<f64> = b.iter().zip(&az).map(|(bi, ai)| bi - ai).collect();
            precondition(&mut rounding)?;
            // a non-finite correction counts as a misrepresentation
            let (y, rounding, z) = (norm(&y), norm(&rounding), norm(&z));
            let faithful =
                y <= CORRECT_ABOVE * z || (rounding <= ROUNDING_LIMIT * z && y <= ROUNDING_MARGIN * rounding);
            if !faithful {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Preconditioned conjugate gradients for (K + sM)δ = r from δ = 0, given y = P⁻¹r.
    fn cg(
        &self,
        s: f64,
        mut r: Vec<f64>,
        mut y: Vec<f64>,
        precondition: &mut dyn FnMut(&mut [f64]) -> Result<(), ComputeError>,
    ) -> Result<Vec<f64>, ComputeError> {
        let mut z = vec![0.0; r.len()];
        let mut p = y.clone();
        let mut ry = dot(&r, &y);
        let first = norm(&y);
        for _ in 0..CG_STEPS {
            let q = self.times(s, &p);
            let pq = dot(&p, &q);
            if !(ry > 0.0 && pq > 0.0 && ry.is_finite() && pq.is_finite()) {
                break;
            }
            let alpha = ry / pq;
            z.iter_mut().zip(&p).for_each(|(zi, pi)| *zi += alpha * pi);
            r.iter_mut().zip(&q).for_each(|(ri, qi)| *ri -= alpha * qi);
            if alpha.abs() * norm(&p) <= 1e-3 * first {
                break;
            }
            y.copy_from_slice(&r);
            precondition(&mut y)?;
            let next = dot(&r, &y);
            let beta = next / ry;
            ry = next;
            p.iter_mut().zip(&y).for_each(|(pi, yi)| *pi = yi + beta * *pi);
        }
        Ok(z)
    }
}

/// Relative correction of an assembled solve above which the solves are corrected to the elements' K [-]:
/// below it the Newton refinement of the pairs, which starts from such solves, converges anyway.
const CORRECT_ABOVE: f64 = 1e-8;

/// How many times the assembled solve's own rounding correction the elements' correction may be before the
/// assembled values count as misrepresenting the elements' K [-]: both are ε·κ-sized when the values are
/// faithful (they differ by rounding of the products), the elements' one O(1) when a soft spring is lost.
const ROUNDING_MARGIN: f64 = 100.0;

/// Largest own rounding ‖P⁻¹(b − (K_a + sM)z)‖/‖z‖ of the assembled solve at which a faithful pencil is solved
/// without corrections [-]: Lanczos on an operator good to 1e-4 still finds every wanted pair, and the Newton
/// refinement takes them to the elements' accuracy; beyond it the corrections run whatever the cause.
const ROUNDING_LIMIT: f64 = 1e-4;

/// Most conjugate-gradient steps of one corrected solve: the soft directions that the assembled K misrepresents
/// cost about one step each [-].
const CG_STEPS: usize = 200;

/// Lanczos on (K + σM)⁻¹M; with `probe = Some(steps)` it stops after that many steps, converged or not.
/// Returns the `count` wanted Ritz pairs, converged, and the next `extra` ones as they are.
///
/// The wanted pairs are checked for completeness by Sylvester's law of inertia ([`inertia::missing`]): a
/// single Krylov sequence holds one direction of each eigenspace, so copies of a repeated eigenvalue (a hub
/// with many equal branches) come only from rounding, late or never, and the Ritz values can converge with
/// copies missing while every residual is tiny. When the LDLᵀ of K − cM (c halfway below the highest wanted
/// value, [`inertia::missing`]) counts more eigenvalues below c than were found, the found pairs are locked and Lanczos is run again
/// from a fresh start M-orthogonal to them; the union's lowest `count` are checked again, at most
/// [`MAX_RESTARTS`] times, after which the solve fails rather than return an incomplete set.
fn lanczos_lowest(
    sh: &Shifted<'_>,
    sigma: f64,
    count: usize,
    extra: usize,
    probe: Option<usize>,
) -> Result<(Vec<SymPair>, Operator), ComputeError> {
    let (pattern, m) = (sh.pattern, sh.m);
    let n = pattern.n();
    let (sigma, mut lu) = ShiftedSolver::new(pattern, sh.k, m, sigma)?;
    let corrected = sh.misrepresents(sigma, &mut |x| lu.solve_in_place(x))?;
    let first = Run { count, extra, probe, locked: &[], columns: None };
    let (mut found, _) = lanczos_run(sh, sigma, &mut lu, corrected, &first)?;
    let done = |found: Vec<SymPair>, solver: ShiftedSolver| Ok((found, Operator { sigma, solver, corrected }));
    if probe.is_some() || corrected {
        // a probe wants the scale only; with corrected solves the operator is the elements' K, whose inertia the
        // assembled LDLᵀ does not count (the softest eigenvalues of the two can differ by a factor of two)
        return done(found, lu);
    }
    let mut restarts = 0;
    loop {
        let wanted = count.min(found.len());
        let values: Vec<f64> = found[..wanted].iter().map(|p| p.value).collect();
        let check = inertia::missing(pattern, sh.k, m, &values, sigma)?;
        let Some(check) = check.filter(|c| c.missing > 0) else { return done(found, lu) };
        if restarts == MAX_RESTARTS || wanted + count > n {
            return Err(ComputeError::failed(
                "undamped modes: Lanczos",
                format!(
                    "the Sturm count finds {} eigenvalue(s) below {:.6e} rad²/s², Lanczos {} after {restarts} \
                     restart(s)",
                    check.below,
                    check.cut,
                    check.below - check.missing
                ),
            ));
        }
        restarts += 1;
        let locked: Vec<SymPair> = found.drain(..wanted).collect();
        let again = Run { count, extra, probe: None, locked: &locked, columns: None };
        let (more, _) = lanczos_run(sh, sigma, &mut lu, corrected, &again)?;
        found = inertia::merge(locked, more, count, extra);
    }
}

/// The shift-inverted operator a [`lanczos_lowest`] ran on: its shift [rad²/s²], its factorisation of K + σM and
/// whether its solves were corrected to the elements' K ([`Shifted::misrepresents`]).
struct Operator {
    sigma: f64,
    solver: ShiftedSolver,
    corrected: bool,
}

/// Most Lanczos restarts of [`lanczos_lowest`] for missing copies of repeated eigenvalues [-]: each restart finds
/// at least one more copy of every repeated eigenvalue among the wanted ones.
const MAX_RESTARTS: usize = 40;

/// Most columns of a Lanczos basis for `wanted` Ritz vectors before it is restarted [-]: three times as many,
/// and at least 40 more. Measured on the hub with 10 000 branches (100 000 DOFs, 30 + 30 modes; its repeated
/// eigenvalues make Lanczos take 250–430 steps unrestarted): 2× took 20–22 s and 0.48–0.56 GB, 3× 17.7 s and
/// 0.45 GB, no restart 27.5 s and 0.66 GB; a chain converges in 71 steps, before any restart.
fn restart_columns(wanted: usize) -> usize {
    (3 * wanted).max(wanted + 40)
}

/// Ritz vectors kept at a thick restart of a basis of `columns` for `wanted` [-]: the wanted ones and half of
/// the rest (the next Ritz vectors hold what the wanted ones still miss).
fn kept_at_restart(wanted: usize, columns: usize) -> usize {
    wanted + columns.saturating_sub(wanted) / 2
}

/// Most thick restarts of one Lanczos run [-]: each adds at least 20 new directions; a run that needs more
/// fails with its worst residual estimate instead of going on.
const MAX_CYCLES: usize = 200;

/// What one [`lanczos_run`] is to find.
struct Run<'l> {
    /// Ritz pairs that must converge [-].
    count: usize,
    /// Ritz vectors returned after them as they are [-].
    extra: usize,
    /// `Some(steps)`: a probe of the spectrum's scale, values only, after that many steps, converged or not.
    probe: Option<usize>,
    /// Pairs found by earlier runs: the run stays M-orthogonal to them.
    locked: &'l [SymPair],
    /// Most basis columns before a thick restart; `None` for [`restart_columns`] [-].
    columns: Option<usize>,
}

/// What a [`lanczos_run`] took (read by the tests: the modal results report residuals, not solver steps).
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(test), allow(dead_code))]
struct RunStats {
    /// Solves with the shifted operator [-].
    steps: usize,
    /// Thick restarts [-].
    restarts: usize,
    /// The basis' most columns [-].
    columns: usize,
}

/// One Lanczos run of [`lanczos_lowest`] on the solver `lu` at `sigma`, M-orthogonal to the `locked` pairs.
///
/// Thick-restarted (Wu & Simon 2000, "Thick-restart Lanczos method for large symmetric eigenvalue problems",
/// SIAM J. Matrix Anal. Appl. 22(2)): when the basis reaches [`restart_columns`] it is replaced in place by
/// its [`kept_at_restart`] largest Ritz vectors Y = B·S, and the recurrence goes on from the last residual
/// direction, so memory is O(n·(count + extra)), not O(n·steps). The projected matrix is then
/// diag(θ) bordered by the coupling β·s_last,i of each kept vector to the new one (an arrow), followed by the
/// tridiagonal part; the residual estimate β·|s_last,i| holds as before. A run that converges before the
/// first restart is plain Lanczos (the same arithmetic). Every vector is reorthogonalised against the whole
/// basis, as in ARPACK's restarted Lanczos: with the basis bounded, that costs O(n·columns) per step.
///
/// Why not partial reorthogonalisation: Simon's ω recurrence (Math. Comp. 42 (1984)) was built into this loop
/// and measured on the 20 lowest modes of a 3 000-inertia chain (50 steps). Shift-invert converges fast, so
/// ‖T‖/β is large and the estimated loss of orthogonality grows by that factor per step: at Simon's threshold
/// √ε, 28 of the 50 steps still reorthogonalised and the Ritz vectors came out M-orthonormal only to 2e-10
/// (the damped modes are projected on them); at ε^(3/4), 49 of 50. The reorthogonalisation is 6 % of
/// `modes` on the 100 000 chain, so the saving would have been about 3 % for a loss of orthonormality.
fn lanczos_run(
    sh: &Shifted<'_>,
    sigma: f64,
    lu: &mut ShiftedSolver,
    correct: bool,
    run: &Run<'_>,
) -> Result<(Vec<SymPair>, RunStats), ComputeError> {
    let Run { count, extra, probe, locked, .. } = *run;
    let pattern = sh.pattern;
    let n = pattern.n();
    let mass = MassProduct::new(pattern, sh.m);
    // w = (K + σM)⁻¹·Mv, given Mv
    let op = |mv: &[f64], lu: &mut ShiftedSolver| -> Result<Vec<f64>, ComputeError> {
        let mut w = mv.to_vec();
        lu.solve_in_place(&mut w)?;
        if correct { sh.solve(sigma, mv, w, &mut |x| lu.solve_in_place(x)) } else { Ok(w) }
    };
    // a restart starts from another random vector (the locked pairs are nearly in the first one's span)
    let mut rng = dense::XorShift::new(0x9e37_79b9_7f4a_7c15 ^ (locked.len() as u64).wrapping_mul(0x2545_f491));
    // the basis can hold no more than the space M-orthogonal to the locked vectors; probes run their few steps
    // without a restart
    let room = n - locked.len();
    let wanted = (count + extra).min(room);
    let columns = probe.or(run.columns).unwrap_or_else(|| restart_columns(wanted)).min(room);
    // the Lanczos vectors, column-major n × steps: the reorthogonalisation and the Ritz vectors are then
    // matrix–vector and matrix–matrix products (vectorised), not loops of dot products
    let mut basis = Basis::new(n);
    for p in locked {
        basis.lock(&p.vector);
    }
    // the projected matrix: `theta` and `arrow` of the vectors kept at the last restart, then the
    // tridiagonal part of the steps since
    let mut projected = Projected::default();
    // the caller scales M to a unit diagonal, so a plain random start has M-weight on every DOF
    let mut v = rng.vector(n);
    m_orthonormalise(&mass, &basis, &mut v);
    let tol = 1e-13;
    // shift-invert separates the wanted values well: first look after count + 20 steps, then every tenth
    let mut check_at = if probe.is_some() { columns } else { (count + 20).min(columns) };
    let (mut cycles, mut total_steps) = (0usize, 0usize);
    loop {
        let mv = mass.apply(&v);
        basis.push(&v);
        total_steps += 1;
        let mut w = op(&mv, lu)?;
        let a = dot(&mv, &w);
        // the recurrence first (w −= αv + βv_prev, or the arrow's Σ β s_i y_i right after a restart, O(n·kept)
        // once per cycle); then full reorthogonalisation (classical Gram–Schmidt in the M inner product)
        // removes what rounding left along the older vectors, a second pass only when the first removed most
        // of w (Daniel, Gragg, Kaufman & Stewart 1976: ‖w‖_M fell below 1/√2 of itself), which after the
        // recurrence is rare: a pass reads the whole basis twice
        w.iter_mut().zip(&v).for_each(|(wi, vi)| *wi -= a * vi);
        let kept = projected.theta.len();
        if basis.steps == kept + 1 {
            for (i, &c) in projected.arrow.iter().enumerate() {
                let y = basis.column(i).expect("a kept vector");
                w.iter_mut().zip(y).for_each(|(wi, yi)| *wi -= c * yi);
            }
        } else if let (Some(&b), Some(prev)) = (projected.beta.last(), basis.column(basis.steps.wrapping_sub(2))) {
            w.iter_mut().zip(prev).for_each(|(wi, pi)| *wi -= b * pi);
        }
        projected.alpha.push(a);
        let mut mw = mass.apply(&w);
        let before = dot(&w, &mw).max(0.0).sqrt();
        basis.orthogonalise(&mut w, &mw);
        mw = mass.apply(&w);
        if dot(&w, &mw).max(0.0).sqrt() < std::f64::consts::FRAC_1_SQRT_2 * before {
            basis.orthogonalise(&mut w, &mw);
            mw = mass.apply(&w);
        }
        let bnorm = dot(&w, &mw).max(0.0).sqrt();
        let scale = projected.scale();
        let steps = basis.steps;
        let breakdown = bnorm <= 1e-14 * scale;
        let full = steps == columns;
        if steps >= check_at || full {
            let (theta, s) = projected.eigen()?;
            // largest θ first
            let mut order: Vec<usize> = (0..steps).collect();
            order.sort_by(|&x, &y| theta[y].total_cmp(&theta[x]));
            let first = &order[..count.min(steps)];
            let converged = first.iter().all(|&i| bnorm * s[(steps - 1, i)].abs() <= tol * theta[i].abs());
            // the basis spans all the room (exact), or a probe has taken its steps
            let last = steps == room || (full && probe.is_some());
            if (converged && first.len() == count) || last {
                let stats = RunStats { steps: total_steps, restarts: cycles, columns };
                if probe.is_some() {
                    // a probe wants the scale of the spectrum: values only, no Ritz vectors (n·steps each)
                    let values = first
                        .iter()
                        .map(|&i| SymPair { value: 1.0 / theta[i] - sigma, vector: Vec::new(), residual: 0.0 })
                        .collect();
                    return Ok((values, stats));
                }
                let chosen = &order[..(count + extra).min(steps)];
                // X = B·S for the chosen Ritz vectors, one product (B is read once)
                let sc = Mat::<f64>::from_fn(steps, chosen.len(), |r, c| s[(r, chosen[c])]);
                let mut xs = Mat::<f64>::zeros(n, chosen.len());
                faer::linalg::matmul::matmul(
                    xs.as_mut(),
                    faer::Accum::Replace,
                    basis.vectors(),
                    sc.as_ref(),
                    1.0,
                    Par::Seq,
                );
                drop(basis);
                let mut out = Vec::with_capacity(chosen.len());
                for (c, &i) in chosen.iter().enumerate() {
                    let x = (0..n).map(|r| xs[(r, c)]).collect();
                    out.push(SymPair { value: 1.0 / theta[i] - sigma, vector: x, residual: 0.0 });
                }
                return Ok((out, stats));
            }
            if full {
                if cycles == MAX_CYCLES {
                    let worst =
                        first.iter().map(|&i| bnorm * s[(steps - 1, i)].abs() / theta[i].abs()).fold(0.0, f64::max);
                    return Err(ComputeError::failed(
                        "undamped modes: Lanczos",
                        format!(
                            "the lowest {count} not converged after {cycles} restarts ({total_steps} steps): \
                             worst relative residual estimate {worst:.3e} against {tol:e}"
                        ),
                    ));
                }
                cycles += 1;
                // thick restart: the basis becomes its largest Ritz vectors, the recurrence goes on from w
                let keep = &order[..kept_at_restart(wanted, columns).min(steps)];
                let sk = Mat::<f64>::from_fn(steps, keep.len(), |r, c| s[(r, keep[c])]);
                basis.restart(sk.as_ref());
                projected = Projected {
                    theta: keep.iter().map(|&i| theta[i]).collect(),
                    arrow: keep.iter().map(|&i| if breakdown { 0.0 } else { bnorm * s[(steps - 1, i)] }).collect(),
                    ..Projected::default()
                };
                check_at = (keep.len() + 10).min(columns);
                if breakdown {
                    let mut fresh = rng.vector(n);
                    m_orthonormalise(&mass, &basis, &mut fresh);
                    v = fresh;
                } else {
                    v = w.iter().map(|x| x / bnorm).collect();
                }
                continue;
            }
            check_at = (steps + 10).min(columns);
        }
        if breakdown {
            // invariant subspace found: continue with a fresh direction orthogonal to the basis
            projected.beta.push(0.0);
            let mut fresh = rng.vector(n);
            m_orthonormalise(&mass, &basis, &mut fresh);
            v = fresh;
        } else {
            projected.beta.push(bnorm);
            v = w.iter().map(|x| x / bnorm).collect();
        }
    }
}

/// The matrix Lanczos projects onto its basis, BᵀM(K + σM)⁻¹MB: the Ritz values `theta` of the vectors kept at
/// the last thick restart on the diagonal, bordered by their couplings `arrow` to the first vector after it,
/// then the tridiagonal part (`alpha` on the diagonal, `beta` beside it): values μ = 1/(λ + σ) [s²/rad²].
#[derive(Default)]
struct Projected {
    theta: Vec<f64>,
    arrow: Vec<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
}

impl Projected {
    /// The largest |entry| on the diagonal, the scale for a breakdown [s²/rad²].
    fn scale(&self) -> f64 {
        self.theta.iter().chain(&self.alpha).fold(0.0f64, |s, x| s.max(x.abs()))
    }

    /// Eigenvalues and eigenvectors (columns), in the dense solver's order.
    fn eigen(&self) -> Result<(Vec<f64>, Mat<f64>), ComputeError> {
        let kept = self.theta.len();
        let m = kept + self.alpha.len();
        let t = Mat::<f64>::from_fn(m, m, |i, j| {
            let (lo, hi) = (i.min(j), i.max(j));
            if hi < kept {
                if i == j { self.theta[i] } else { 0.0 }
            } else if lo < kept {
                if hi == kept { self.arrow[lo] } else { 0.0 }
            } else if i == j {
                self.alpha[i - kept]
            } else if hi == lo + 1 {
                self.beta[lo - kept]
            } else {
                0.0
            }
        });
        let e = t
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| ComputeError::failed("Lanczos: projected eigensolver", format!("{e:?}")))?;
        Ok(((0..m).map(|i| e.S()[i]).collect(), e.U().to_owned()))
    }
}

/// Solver of (K + σM)z = b for Lanczos: a sparse Cholesky, or the sparse LU when no σ up to 10¹²× the wanted
/// one gives a positive definite K + σM.
///
/// Why Cholesky first: its rounding errors are small relative to √(a_ii a_jj) entry by entry (invariant under
/// diagonal scaling), so the soft DOFs of a train whose stiffnesses and inertias span many decades keep their
/// digits; the pivoting LU compares entries across DOFs of very different scale and can lose all of them.
pub(crate) enum ShiftedSolver {
    Cholesky(faer::sparse::linalg::solvers::Llt<usize, f64>, usize),
    Lu(Box<SparseLuReal>),
}

impl ShiftedSolver {
    /// The solver and the shift it holds: K's rounding (k_ii = Σ k_e) makes K + σM indefinite when σM is below
    /// ε|K| (a free train), so σ is raised tenfold until the Cholesky exists; a higher σ only slows Lanczos.
    pub(crate) fn new(pattern: &Pattern, k: &[f64], m: &[f64], sigma: f64) -> Result<(f64, Self), ComputeError> {
        let sym = pattern.symbolic();
        let mut s = sigma;
        for _ in 0..12 {
            let values: Vec<f64> = k.iter().zip(m).map(|(kk, mm)| kk + s * mm).collect();
            let a = faer::sparse::SparseColMatRef::<'_, usize, f64>::new(sym.as_ref(), &values);
            if let Ok(llt) = a.sp_cholesky(Side::Lower) {
                return Ok((s, ShiftedSolver::Cholesky(llt, pattern.n())));
            }
            s *= 10.0;
        }
        let values: Vec<f64> = k.iter().zip(m).map(|(kk, mm)| kk + sigma * mm).collect();
        let mut lu = SparseLuReal::new(pattern)?;
        lu.factor(&values)?;
        Ok((sigma, ShiftedSolver::Lu(Box::new(lu))))
    }

    pub(crate) fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), ComputeError> {
        match self {
            ShiftedSolver::Cholesky(llt, n) => {
                use faer::prelude::Solve;
                llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(b, *n, 1));
                if b.iter().all(|v| v.is_finite()) {
                    Ok(())
                } else {
                    Err(ComputeError::Singular {
                        context: "Lanczos: sparse Cholesky solve".into(),
                        detail: "the solution is not finite".into(),
                    })
                }
            }
            ShiftedSolver::Lu(lu) => lu.solve_in_place(b),
        }
    }
}

/// Lanczos vectors B, column-major n × (lead + steps): the `lead` locked vectors of earlier runs (kept only for
/// the orthogonalisation), then the `steps` Lanczos vectors of this run.
///
/// M·B is not kept: the M inner products of a vector w with the basis are Bᵀ(Mw), one sparse product of w per
/// orthogonalisation instead of n·steps more stored values (half the memory of a long run: 720 MB at 10⁶ DOFs
/// and 90 steps).
struct Basis {
    n: usize,
    lead: usize,
    steps: usize,
    b: Vec<f64>,
}

impl Basis {
    /// An empty basis. Its storage grows with the steps (not reserved for the most columns up front: a run that
    /// converges early, or 1 000 wanted modes at 10⁶ DOFs, should not ask for gigabytes it never uses).
    fn new(n: usize) -> Self {
        Basis { n, lead: 0, steps: 0, b: Vec::new() }
    }

    /// A locked vector (M-orthonormal to the others), before the first Lanczos vector.
    fn lock(&mut self, v: &[f64]) {
        debug_assert_eq!(self.steps, 0);
        self.b.extend_from_slice(v);
        self.lead += 1;
    }

    fn push(&mut self, v: &[f64]) {
        self.b.extend_from_slice(v);
        self.steps += 1;
    }

    /// Thick restart: the Lanczos vectors become B·S, S of `steps` rows (the locked vectors stay), in place.
    fn restart(&mut self, s: faer::MatRef<'_, f64>) {
        debug_assert_eq!(s.nrows(), self.steps);
        let start = self.lead * self.n;
        dense::right_multiply_in_place(&mut self.b[start..], self.n, self.steps, s);
        self.steps = s.ncols();
        self.b.truncate(start + self.steps * self.n);
    }

    /// Lanczos vector `j`, if there is one.
    fn column(&self, j: usize) -> Option<&[f64]> {
        let c = self.lead + j;
        (j < self.steps).then(|| &self.b[c * self.n..(c + 1) * self.n])
    }

    /// The Lanczos vectors of this run (not the locked ones).
    fn vectors(&self) -> faer::MatRef<'_, f64> {
        faer::MatRef::from_column_major_slice(&self.b[self.lead * self.n..], self.n, self.steps)
    }

    /// w ← w − B·Bᵀ(Mw) over the locked and the Lanczos vectors, `mw` = M·w: one classical Gram–Schmidt pass in
    /// the M inner product.
    fn orthogonalise(&self, w: &mut [f64], mw: &[f64]) {
        let columns = self.lead + self.steps;
        if columns == 0 {
            return;
        }
        let b = faer::MatRef::from_column_major_slice(&self.b, self.n, columns);
        let mut h = Mat::<f64>::zeros(columns, 1);
        let mwr = faer::MatRef::from_column_major_slice(mw, self.n, 1);
        faer::linalg::matmul::matmul(h.as_mut(), faer::Accum::Replace, b.transpose(), mwr, 1.0, Par::Seq);
        let wm = faer::MatMut::from_column_major_slice_mut(w, self.n, 1);
        faer::linalg::matmul::matmul(wm, faer::Accum::Add, b, h.as_ref(), -1.0, Par::Seq);
    }
}

/// y = M·x in the Lanczos loop: elementwise when M is diagonal (lumped inertias without gear or shaft-mode
/// coupling; the scaled M is then the identity to rounding), else the sparse product.
///
/// Why: a Lanczos step takes three to four M-products besides one solve, and the sparse product's index
/// traffic made them the larger part of a step on a chain. The elementwise product gives the same bits: the
/// sparse product adds only exact zeros besides m_ii·x_i to y_i = 0.
struct MassProduct<'a> {
    pattern: &'a Pattern,
    m: &'a [f64],
    diagonal: Option<Vec<f64>>,
}

impl<'a> MassProduct<'a> {
    fn new(pattern: &'a Pattern, m: &'a [f64]) -> Self {
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let diagonal_only = (0..pattern.n()).all(|j| (cp[j]..cp[j + 1]).all(|p| ri[p] == j || m[p] == 0.0));
        let diagonal =
            diagonal_only.then(|| (0..pattern.n()).map(|i| pattern.position(i, i).map_or(0.0, |p| m[p])).collect());
        MassProduct { pattern, m, diagonal }
    }

    fn apply(&self, x: &[f64]) -> Vec<f64> {
        match &self.diagonal {
            Some(d) => x.iter().zip(d).map(|(xi, di)| di * xi).collect(),
            None => matvec(self.pattern, self.m, x),
        }
    }
}

fn m_orthonormalise(mass: &MassProduct<'_>, basis: &Basis, v: &mut [f64]) {
    for _ in 0..2 {
        let mv = mass.apply(v);
        basis.orthogonalise(v, &mv);
    }
    let mv = mass.apply(v);
    let s = 1.0 / dot(v, &mv).sqrt();
    v.iter_mut().for_each(|x| *x *= s);
}

/// y = A·x on the pattern.
pub fn matvec(pattern: &Pattern, a: &[f64], x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    pattern.mul_add(a, x, &mut y);
    y
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed–free chain of `n` inertias `j` and springs `k` (the first to ground): K tridiagonal, M = jI.
    fn fixed_free_chain(n: usize, j: f64, k: f64) -> (Pattern, Vec<f64>, Vec<f64>) {
        let pattern = Pattern::new(n, (0..n - 1).flat_map(|i| [(i, i + 1), (i + 1, i)]));
        let (mut kv, mut mv) = (vec![0.0; pattern.nnz()], vec![0.0; pattern.nnz()]);
        for i in 0..n {
            kv[pattern.position(i, i).expect("diagonal")] = if i + 1 < n { 2.0 * k } else { k };
            mv[pattern.position(i, i).expect("diagonal")] = j;
            if i + 1 < n {
                kv[pattern.position(i, i + 1).expect("upper")] = -k;
                kv[pattern.position(i + 1, i).expect("lower")] = -k;
            }
        }
        (pattern, kv, mv)
    }

    /// λ_j = (4k/J)·sin²((2j − 1)π/(2(2n + 1))), j = 1, 2, …: the fixed–free second-difference matrix (Strang,
    /// *Computational Science and Engineering* (2007), §1.5) [rad²/s²].
    fn fixed_free_value(n: usize, j: f64, k: f64, mode: usize) -> f64 {
        let s = ((2 * mode - 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64)).sin();
        4.0 * k / j * s * s
    }

    fn run(pattern: &Pattern, k: &[f64], m: &[f64], count: usize, columns: Option<usize>) -> (Vec<SymPair>, RunStats) {
        let sh = Shifted { pattern, k, m, elements: None };
        let (sigma, mut lu) = ShiftedSolver::new(pattern, k, m, 0.0).expect("K is positive definite");
        let spec = Run { count, extra: 0, probe: None, locked: &[], columns };
        lanczos_run(&sh, sigma, &mut lu, false, &spec).expect("Lanczos converges")
    }

    #[test]
    fn thick_restarted_lanczos_in_a_basis_of_30_finds_the_20_lowest_of_a_3000_inertia_chain_to_1e12() {
        let (n, j, k, count) = (3000, 1.0, 1.0e4, 20);
        let (pattern, kv, mv) = fixed_free_chain(n, j, k);
        let (pairs, stats) = run(&pattern, &kv, &mv, count, Some(30));
        // the basis never held more than 30 vectors, and it had to restart to get there
        assert_eq!(stats.columns, 30);
        assert!(stats.restarts >= 2, "{stats:?}");
        let unrestarted = run(&pattern, &kv, &mv, count, Some(n)).1;
        assert_eq!(unrestarted.restarts, 0);
        assert!(stats.steps > unrestarted.steps, "{stats:?} against {unrestarted:?}");
        assert_eq!(pairs.len(), count);
        let mut values: Vec<f64> = pairs.iter().map(|p| p.value).collect();
        values.sort_by(f64::total_cmp);
        for (i, v) in values.iter().enumerate() {
            let want = fixed_free_value(n, j, k, i + 1);
            assert!((v - want).abs() <= 1e-12 * want, "mode {}: {v:e} against {want:e}", i + 1);
        }
        // the Ritz vectors are eigenvectors, M-orthonormal: ‖Kx − λMx‖ ≤ 1e-9·‖K‖‖x‖ and |xᵢᵀMxⱼ − δᵢⱼ| ≤ 1e-10
        let knorm = pattern.frobenius(&kv);
        for p in &pairs {
            let kx = matvec(&pattern, &kv, &p.vector);
            let mx = matvec(&pattern, &mv, &p.vector);
            let r: f64 = kx.iter().zip(&mx).map(|(a, b)| (a - p.value * b).powi(2)).sum::<f64>().sqrt();
            assert!(r <= 1e-9 * knorm * norm(&p.vector), "residual {r:e} at λ = {:e}", p.value);
        }
        for (a, pa) in pairs.iter().enumerate() {
            let ma = matvec(&pattern, &mv, &pa.vector);
            for (b, pb) in pairs.iter().enumerate() {
                let g = dot(&ma, &pb.vector) - if a == b { 1.0 } else { 0.0 };
                assert!(g.abs() <= 1e-10, "xᵀMy − δ = {g:e} for pairs {a}, {b}");
            }
        }
    }
}
