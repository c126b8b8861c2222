//! Jacobian $J = \partial f/\partial x$: analytic values on a fixed pattern, or finite differences
//! with column colouring (Curtis–Powell–Reid grouping).
//!
//! Columns that share no row can be perturbed together: one extra evaluation of $f$ then yields
//! all of them. A tridiagonal Jacobian needs 3 evaluations whatever n is, instead of n.

use super::error::SolverError;
use super::options::UROUND;
use super::problem::{OdeSystem, Rhs, check_finite};
use super::sparsity::SparsityPattern;

/// A partition of the columns into groups that share no row (a colouring of the column
/// intersection graph), found greedily in column order.
///
/// # Examples
///
/// ```
/// use torvib::solver::{ColumnColouring, SparsityPattern};
/// let c = ColumnColouring::greedy(&SparsityPattern::tridiagonal(100));
/// assert_eq!(c.n_colours(), 3);
/// ```
///
/// # References
///
/// A. R. Curtis, M. J. D. Powell, J. K. Reid, *On the estimation of sparse Jacobian matrices*,
/// J. Inst. Math. Appl. 13 (1974) 117–119.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnColouring {
    colour: Vec<usize>,
    groups: Vec<Vec<usize>>,
}

impl ColumnColouring {
    /// Greedy colouring: each column gets the smallest colour not used by a column sharing a row.
    pub fn greedy(pattern: &SparsityPattern) -> Self {
        let n = pattern.n();
        let mut rows_of_col: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut cols_of_row: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(i, j) in pattern.entries() {
            rows_of_col[j].push(i);
            cols_of_row[i].push(j);
        }
        let mut colour = vec![usize::MAX; n];
        // mark[c] == j means colour c is forbidden for column j
        let mut mark: Vec<usize> = Vec::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for j in 0..n {
            for &i in &rows_of_col[j] {
                for &k in &cols_of_row[i] {
                    let c = colour[k];
                    if c != usize::MAX {
                        mark[c] = j;
                    }
                }
            }
            let c = (0..mark.len()).find(|&c| mark[c] != j).unwrap_or(mark.len());
            if c == mark.len() {
                mark.push(usize::MAX);
                groups.push(Vec::new());
            }
            colour[j] = c;
            groups[c].push(j);
        }
        Self { colour, groups }
    }

    /// Number of colours (= RHS evaluations per finite-difference Jacobian).
    pub fn n_colours(&self) -> usize {
        self.groups.len()
    }

    /// Colour of column `j`.
    pub fn colour_of(&self, j: usize) -> usize {
        self.colour[j]
    }

    /// Columns of each colour.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }
}

/// Result of [`fd_jacobian`].
#[derive(Debug, Clone, PartialEq)]
pub struct FdJacobian {
    /// Values on the pattern (or dense by columns if no pattern was given).
    pub values: Vec<f64>,
    /// Evaluations of $f$ spent (excluding $f(t, x)$ itself).
    pub n_rhs: usize,
}

/// Finite-difference Jacobian at $(t, x)$ exactly as the solver computes it.
///
/// # Input
///
/// * `pattern` — `Some`: colour-grouped differences, values in pattern order; `None`: dense,
///   n evaluations, values by columns.
///
/// # Output
///
/// The values and the number of extra RHS evaluations (the number of colours, or n).
/// The increment for column j is $\delta_j = \sqrt{u \max(10^{-5}, |x_j|)}$, $u = 10^{-16}$, as
/// in RADAU5, so the error is $O(\delta_j)$ relative.
///
/// # Examples
///
/// ```
/// use torvib::solver::{fd_jacobian, FnSystem, SparsityPattern};
/// let mut sys = FnSystem::new(2, |_t: f64, x: &[f64], f: &mut [f64]| {
///     f[0] = x[0] * x[0];
///     f[1] = 3.0 * x[1];
/// });
/// let p = SparsityPattern::diagonal(2);
/// let jac = fd_jacobian(&mut sys, 0.0, &[2.0, 1.0], Some(&p)).unwrap();
/// assert_eq!(jac.n_rhs, 1); // both columns in one group
/// assert!((jac.values[0] - 4.0).abs() < 1e-6 && (jac.values[1] - 3.0).abs() < 1e-6);
/// ```
pub fn fd_jacobian(
    sys: &mut dyn Rhs,
    t: f64,
    x: &[f64],
    pattern: Option<&SparsityPattern>,
) -> Result<FdJacobian, SolverError> {
    let n = sys.nstates();
    if x.len() != n {
        return Err(SolverError::DimensionMismatch { what: "x", expected: n, got: x.len() });
    }
    if let Some(p) = pattern
        && p.n() != n
    {
        return Err(SolverError::DimensionMismatch { what: "pattern dimension", expected: n, got: p.n() });
    }
    check_finite("x", x)?;
    let mut jac = JacobianStore::new(n, pattern.cloned(), false);
    let mut f0 = vec![0.0; n];
    sys.rhs(t, x, &mut f0);
    let mut y = x.to_vec();
    let mut work = vec![0.0; n];
    let n_rhs = jac.finite_differences(sys, t, &mut y, &f0, &mut work);
    Ok(FdJacobian { values: jac.values, n_rhs })
}

/// The solver's Jacobian: structure, colouring and current values.
#[derive(Debug, Clone)]
pub(crate) struct JacobianStore {
    n: usize,
    pattern: Option<SparsityPattern>,
    /// For each column: (row, index into `values`).
    col_entries: Vec<Vec<(usize, usize)>>,
    colouring: Option<ColumnColouring>,
    pub analytic: bool,
    /// Values on the pattern (pattern order) or dense n×n by columns.
    pub values: Vec<f64>,
    delta: Vec<f64>,
    saved: Vec<f64>,
}

impl JacobianStore {
    pub fn new(n: usize, pattern: Option<SparsityPattern>, analytic: bool) -> Self {
        let (col_entries, colouring, len) = match &pattern {
            Some(p) => {
                let mut ce = vec![Vec::new(); n];
                for (k, &(i, j)) in p.entries().iter().enumerate() {
                    ce[j].push((i, k));
                }
                (ce, Some(ColumnColouring::greedy(p)), p.nnz())
            }
            None => (Vec::new(), None, n * n),
        };
        Self {
            n,
            pattern,
            col_entries,
            colouring,
            analytic,
            values: vec![0.0; len],
            delta: vec![0.0; n],
            saved: vec![0.0; n],
        }
    }

    pub fn pattern(&self) -> Option<&SparsityPattern> {
        self.pattern.as_ref()
    }

    /// Number of RHS evaluations of one finite-difference Jacobian.
    #[cfg(test)]
    pub fn fd_cost(&self) -> usize {
        self.colouring.as_ref().map_or(self.n, |c| c.n_colours())
    }

    /// Evaluates the Jacobian at (t, y); `f0 = f(t, y)`. Returns the RHS evaluations spent.
    pub fn evaluate(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &mut [f64], f0: &[f64], work: &mut [f64]) -> usize {
        if self.analytic {
            sys.jacobian(t, y, &mut self.values);
            0
        } else {
            self.finite_differences(sys, t, y, f0, work)
        }
    }

    /// Finite differences; `y` is perturbed in place and restored exactly.
    fn finite_differences(&mut self, sys: &mut dyn Rhs, t: f64, y: &mut [f64], f0: &[f64], work: &mut [f64]) -> usize {
        let n = self.n;
        let increment = |yj: f64| (UROUND * yj.abs().max(1e-5)).sqrt();
        match &self.colouring {
            None => {
                for j in 0..n {
                    let saved = y[j];
                    let d = increment(saved);
                    y[j] = saved + d;
                    // the increment actually represented in floating point
                    let d = y[j] - saved;
                    sys.rhs(t, y, work);
                    y[j] = saved;
                    let col = &mut self.values[j * n..(j + 1) * n];
                    for i in 0..n {
                        col[i] = (work[i] - f0[i]) / d;
                    }
                }
                n
            }
            Some(colouring) => {
                for group in colouring.groups() {
                    for &j in group {
                        self.saved[j] = y[j];
                        y[j] = self.saved[j] + increment(self.saved[j]);
                        // the increment actually represented in floating point
                        self.delta[j] = y[j] - self.saved[j];
                    }
                    sys.rhs(t, y, work);
                    for &j in group {
                        y[j] = self.saved[j];
                        let d = self.delta[j];
                        for &(i, k) in &self.col_entries[j] {
                            self.values[k] = (work[i] - f0[i]) / d;
                        }
                    }
                }
                colouring.n_colours()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pentadiagonal_needs_five_colours() {
        let c = ColumnColouring::greedy(&SparsityPattern::banded(50, 2, 2));
        assert_eq!(c.n_colours(), 5);
        let j = JacobianStore::new(50, Some(SparsityPattern::banded(50, 2, 2)), false);
        assert_eq!(j.fd_cost(), 5);
    }
}
