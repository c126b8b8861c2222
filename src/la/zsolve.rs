//! The complex solve Z·x = f of the sweeps (Z(ω) of the transfer functions and the forced response) and of the
//! damped pairs' inverse iteration (Q(λ) = λ²M + λC + K): a complex-symmetric LDLᵀ when Z is symmetric (every
//! drive train so far), checked by its backward error (an a-priori bound from the factor's growth, else the
//! residual, after one step of iterative refinement if needed), with the pivoting sparse LU as the fallback
//! for a non-symmetric Z, a zero pivot or a backward error above [`BACKWARD_ERROR_TOLERANCE`].
//!
//! Why the LDLᵀ first: it keeps the fill of its minimum-degree ordering, which is none on a tree. The
//! pivoting LU orders for AᵀA, where the neighbours of a hub form a clique: a hub with 1 000 branches makes
//! a dense 1 000 × 1 000 block (70 ms per complex factorisation at 10 000 DOFs), 10 000 branches a 1.6 GB one.
//! Its symbolic analysis is therefore made only when a fallback first needs it.
//!
//! Each result depends only on its matrix, never on which thread or which earlier matrix came before, so a
//! sweep gives the same bits for any thread count.

use super::{LANES, Lane, LdltLanes, Pattern, SparseLuComplex, SymmetricLdlt};
use crate::error::ComputeError;
use faer::c64;
use std::sync::Arc;

/// Largest accepted backward error ‖Zx − f‖∞/(‖Z‖∞‖x‖∞ + ‖f‖∞) of the LDLᵀ solve before the LU takes over [-].
pub const BACKWARD_ERROR_TOLERANCE: f64 = 1e-14;

/// Symbolic analyses shared by the threads of one sweep: the LDLᵀ's, or the LU's when the pattern is not
/// structurally symmetric.
pub(crate) struct ZSolverProto {
    pattern: Arc<Pattern>,
    ldlt: Option<SymmetricLdlt>,
    lu: Option<SparseLuComplex>,
}

impl ZSolverProto {
    /// Analyse `pattern` once.
    pub(crate) fn new(pattern: &Pattern) -> Result<Self, ComputeError> {
        let ldlt = SymmetricLdlt::new(pattern)?;
        let lu = if ldlt.is_none() { Some(SparseLuComplex::new(pattern)?) } else { None };
        Ok(Self { pattern: Arc::new(pattern.clone()), ldlt, lu })
    }

    /// A solver for one thread.
    pub(crate) fn solver(&self) -> ZSolver {
        ZSolver {
            pattern: self.pattern.clone(),
            ldlt: self.ldlt.as_ref().map(SymmetricLdlt::share_symbolic),
            lu: self.lu.as_ref().map(SparseLuComplex::share_symbolic),
            b: Vec::new(),
            lanes: None,
            lane_z: Vec::new(),
        }
    }
}

/// One thread's solver (numeric storage reused between matrices).
pub struct ZSolver {
    pattern: Arc<Pattern>,
    ldlt: Option<SymmetricLdlt>,
    /// The fallback, analysed at its first use.
    lu: Option<SparseLuComplex>,
    b: Vec<c64>,
    /// The interleaved factorisations of [`ZSolver::solve_lanes`], made at its first call.
    lanes: Option<LdltLanes>,
    /// One lane's values, for a lane that the scalar path solves again.
    lane_z: Vec<c64>,
}

impl ZSolver {
    /// A solver for matrices on `pattern` (one thread's; a sweep shares its analysis through a proto).
    pub fn new(pattern: &Pattern) -> Result<Self, ComputeError> {
        Ok(ZSolverProto::new(pattern)?.solver())
    }

    /// [`ZSolver::solve`] for [`LANES`] matrices at once, lane `l` of `z` holding the values of the l-th: the
    /// LDLᵀ of every lane interleaved ([`LdltLanes`]), each lane's result the scalar one to the last bit; a lane
    /// that meets a zero pivot or misses the backward-error tolerance is solved again by [`ZSolver::solve`], exactly
    /// as it would have been alone, and so is every lane when one of them is not symmetric.
    pub fn solve_lanes(&mut self, z: &[Lane], x: &mut [&mut [c64]; LANES]) -> [Result<(), ComputeError>; LANES] {
        let mut done = [false; LANES];
        if let Some(l) = self.ldlt.as_ref() {
            let lanes = self.lanes.get_or_insert_with(|| LdltLanes::new(l));
            if lanes.symmetric(z).iter().all(|&s| s) {
                let ok = lanes.factor(z);
                let be = lanes.solve_checked(z, x, BACKWARD_ERROR_TOLERANCE, BACKWARD_ERROR_TOLERANCE);
                done = std::array::from_fn(|l| ok[l] && be[l] <= BACKWARD_ERROR_TOLERANCE);
            }
        }
        std::array::from_fn(|l| {
            if done[l] {
                return Ok(());
            }
            // the lane alone (its x still holds f)
            let mut one = std::mem::take(&mut self.lane_z);
            one.clear();
            one.extend(z.iter().map(|v| v.get(l)));
            let r = self.solve(&one, x[l]);
            self.lane_z = one;
            r
        })
    }

    /// Overwrite `x` (holding f on entry) with the solution of Z·x = f for the values `z` on the pattern.
    /// Fails when the pivoting LU finds Z singular or its solution is not finite.
    pub fn solve(&mut self, z: &[c64], x: &mut [c64]) -> Result<(), ComputeError> {
        if let Some(l) = self.ldlt.as_mut().filter(|l| l.is_symmetric(z))
            && l.factor(z).is_ok()
        {
            self.b.clear();
            self.b.extend_from_slice(x);
            match l.solve_checked(x, BACKWARD_ERROR_TOLERANCE) {
                Ok(be) if be <= BACKWARD_ERROR_TOLERANCE => return Ok(()),
                // one step of iterative refinement with the same factors: x += Z⁻¹(f − Zx)
                Ok(be) if be.is_finite() && l.refine(&self.b, x).is_ok_and(|be| be <= BACKWARD_ERROR_TOLERANCE) => {
                    return Ok(());
                }
                _ => x.copy_from_slice(&self.b),
            }
        }
        let lu = match &mut self.lu {
            Some(lu) => lu,
            None => self.lu.insert(SparseLuComplex::new(&self.pattern)?),
        };
        lu.factor(z)?;
        lu.solve_in_place(x)
    }
}
