//! Completeness of the lowest eigenpairs by Sylvester's law of inertia: the LDLᵀ of K − cM has as many negative
//! pivots as the pencil has eigenvalues below c (for a matrix within the factorisation's backward error), so it
//! counts what a Krylov method cannot see, the copies of a repeated eigenvalue that its one start vector holds
//! only one direction of.
//!
//! References: Parlett, *The Symmetric Eigenvalue Problem* (1998), §3.3 (Sylvester's inertia theorem and
//! spectrum slicing); Ericsson & Ruhe (1980), "The spectral transformation Lanczos method", Math. Comp. 35
//! (the inertia check of the shift-inverted Lanczos).

use super::{Pattern, SymPair};
use crate::error::ComputeError;
use crate::la::SymmetricLdlt;
use faer::c64;

/// The inertia count at a cut just below the highest found eigenvalue.
#[derive(Debug, Clone, Copy)]
pub(super) struct Check {
    /// The cut c [rad²/s²].
    pub cut: f64,
    /// Eigenvalues of the pencil below c, by the inertia of K − cM [-].
    pub below: usize,
    /// How many of them were not found [-].
    pub missing: usize,
}

/// Relative distance within which found eigenvalues count as copies of the highest one [-].
const COPIES: f64 = 1e-8;

/// Check that no eigenvalue below the highest of `values` (the found ones, ascending) was missed, except copies
/// of the highest itself (any of which is as good as another).
///
/// Input: the pencil's values `k`, `m` on `pattern`; `values` ascending; `sigma` > 0 the shift of the Lanczos run
/// (values below 1e-8·σ are rigid-body zeros).
/// Output: `None` when the check cannot be made (nothing but rigid-body modes found, a zero pivot, or a backward
/// error that could move an eigenvalue across the cut); otherwise the count at the cut.
///
/// The cut c lies halfway between the highest found value and the next lower distinct one (or 0): a Krylov
/// method loses copies of repeated eigenvalues, which then sit at or below a found value, and a copy of a lower
/// value is counted below c. Halfway, the LDLᵀ's pivots stay away from zero: with c just below an eigenvalue of
/// a branch, the branch's last pivot is tiny and its fill-in row at the hub grows without bound (a growth of
/// 10⁵·‖K‖ on the 10 001-DOF tree at 10⁻⁶ below). The inertia is exact for a matrix within
/// r = 8(w + 2)·ε·g of K − cM (g = max_k (|L||D||L|ᵀ)_kk, w the longest row of L: the first-order bound of the
/// rows' dot products; Higham, *Accuracy and Stability*, Thm 9.3), which moves no eigenvalue (M scaled to a
/// unit diagonal) by more than r: the count is taken when 10·r is below the distance from c to both neighbours.
pub(super) fn missing(
    pattern: &Pattern,
    k: &[f64],
    m: &[f64],
    values: &[f64],
    sigma: f64,
) -> Result<Option<Check>, ComputeError> {
    let Some(&top) = values.last() else { return Ok(None) };
    if values.len() >= pattern.n() || top <= 1e-8 * sigma {
        return Ok(None);
    }
    let bottom = values.iter().copied().filter(|&v| v >= top * (1.0 - COPIES)).fold(top, f64::min);
    let lower = values.iter().copied().filter(|&v| v < bottom).fold(0.0f64, f64::max);
    let (cut, margin) = (0.5 * (lower + bottom), 0.5 * (bottom - lower));
    let Some(mut ldlt) = SymmetricLdlt::new(pattern)? else { return Ok(None) };
    let shifted: Vec<c64> = k.iter().zip(m).map(|(kk, mm)| c64::new(kk - cut * mm, 0.0)).collect();
    if ldlt.factor(&shifted).is_err() {
        return Ok(None);
    }
    let Some((below, growth, row)) = ldlt.negative_pivots() else { return Ok(None) };
    let radius = 8.0 * (row + 2) as f64 * f64::EPSILON * growth;
    if radius.is_nan() || 10.0 * radius > margin {
        return Ok(None);
    }
    let found = values.iter().filter(|&&v| v < cut).count();
    Ok(Some(Check { cut, below, missing: below.saturating_sub(found) }))
}

/// The `count` lowest of the locked pairs and a restart's converged ones (the restart's first `count`), ascending,
/// then up to `extra` more: the rest of the converged ones, then the restart's unconverged Ritz pairs.
pub(super) fn merge(locked: Vec<SymPair>, restart: Vec<SymPair>, count: usize, extra: usize) -> Vec<SymPair> {
    let mut restart = restart;
    let unconverged = restart.split_off(count.min(restart.len()));
    let mut converged: Vec<SymPair> = locked.into_iter().chain(restart).collect();
    converged.sort_by(|a, b| a.value.total_cmp(&b.value));
    let rest = converged.split_off(count.min(converged.len()));
    converged.extend(rest.into_iter().chain(unconverged).take(extra));
    converged
}
