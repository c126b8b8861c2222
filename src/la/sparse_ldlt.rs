//! Sparse LDLᵀ of a symmetric matrix on a fixed [`Pattern`]: fill-reducing ordering (AMD) and symbolic
//! analysis once, numeric factorisations reusing them.
//!
//! Why beside the LU: the refinement of undamped pairs factors K − λM once per Newton step per pair; the
//! matrix is symmetric (indefinite), and LDLᵀ does half the work of a pivoting LU and no pivot search. It has
//! no pivoting, so a pivot can be tiny: a failed or non-finite factorisation is reported, and the caller
//! falls back to the LU.

use super::Pattern;
use crate::error::ComputeError;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::{Conj, MatMut, Par, Side};

/// Sparse LDLᵀ (lower triangle of the pattern) with a reusable symbolic factorisation and workspace.
pub struct SparseLdltReal {
    pattern: Pattern,
    symbolic: SymbolicCholesky<usize>,
    l: Vec<f64>,
    buffer: MemBuffer,
    factored: bool,
}

impl SparseLdltReal {
    /// Symbolic analysis (AMD ordering, elimination tree) of `pattern`.
    pub fn new(pattern: &Pattern) -> Result<Self, ComputeError> {
        let sym = pattern.symbolic();
        let symbolic = factorize_symbolic_cholesky(
            sym.as_ref(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| ComputeError::failed("sparse LDLT symbolic analysis", format!("{e:?}")))?;
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let l = vec![0.0; symbolic.len_val()];
        Ok(Self { pattern: pattern.clone(), symbolic, l, buffer: MemBuffer::new(req), factored: false })
    }

    /// Numeric factorisation of the symmetric matrix with `values` on the pattern (lower triangle read).
    pub fn factor(&mut self, values: &[f64]) -> Result<(), ComputeError> {
        self.factored = false;
        let sym = self.pattern.symbolic();
        let a = SparseColMatRef::<'_, usize, f64>::new(sym.as_ref(), values);
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.l,
                a,
                Side::Lower,
                LdltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut self.buffer),
                Default::default(),
            )
            .map_err(|e| ComputeError::Singular { context: "sparse LDLT".into(), detail: format!("{e:?}") })?;
        if !self.l.iter().all(|v| v.is_finite()) {
            return Err(ComputeError::Singular { context: "sparse LDLT".into(), detail: "a non-finite factor".into() });
        }
        self.factored = true;
        Ok(())
    }

    /// Solve A·x = b in place. Fails if the result is not finite.
    pub fn solve_in_place(&mut self, b: &mut [f64]) -> Result<(), ComputeError> {
        if !self.factored {
            return Err(ComputeError::failed("sparse LDLT", "solve before a successful factorisation"));
        }
        let n = self.pattern.n();
        let ldlt = LdltRef::<'_, usize, f64>::new(&self.symbolic, &self.l);
        ldlt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(&mut self.buffer),
        );
        if b.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(ComputeError::Singular {
                context: "sparse LDLT solve".into(),
                detail: "the solution is not finite".into(),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ldlt_solves_an_indefinite_tridiagonal() {
        // K − λM of a free-free chain with λ between its eigenvalues: symmetric indefinite
        let n = 60;
        let mut e = Vec::new();
        for i in 0..n - 1 {
            e.push((i, i + 1));
            e.push((i + 1, i));
        }
        let p = Pattern::new(n, e);
        let mut a = vec![0.0; p.nnz()];
        for i in 0..n {
            let springs = if i == 0 || i == n - 1 { 1.0 } else { 2.0 };
            a[p.position(i, i).unwrap()] = springs - 0.7;
            if i + 1 < n {
                a[p.position(i, i + 1).unwrap()] = -1.0;
                a[p.position(i + 1, i).unwrap()] = -1.0;
            }
        }
        let mut ldlt = SparseLdltReal::new(&p).unwrap();
        ldlt.factor(&a).unwrap();
        let x0: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).cos()).collect();
        let mut b = vec![0.0; n];
        p.mul_add(&a, &x0, &mut b);
        ldlt.solve_in_place(&mut b).unwrap();
        for i in 0..n {
            assert!((b[i] - x0[i]).abs() < 1e-10, "{i}: {} vs {}", b[i], x0[i]);
        }
    }
}
