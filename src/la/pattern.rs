//! A fixed sparsity pattern in compressed sparse column form, shared by every matrix of an assembly.
//!
//! Assemblies write element contributions into value arrays laid out on one pattern, so the mass, damping,
//! stiffness and dynamic-stiffness matrices all share it and the sparse LU's symbolic analysis is done once.

use faer::sparse::SymbolicSparseColMat;

/// A square CSC sparsity pattern with sorted row indices in every column.
#[derive(Debug, Clone, PartialEq)]
pub struct Pattern {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl Pattern {
    /// Build the pattern of an `n × n` matrix from (row, column) pairs; duplicates are merged and every diagonal
    /// entry is included (the dynamic stiffness always has one).
    ///
    /// # Panics
    /// Never on valid assemblies; an index ≥ `n` is a programming error and panics.
    pub fn new(n: usize, entries: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let mut cols: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
        for (i, j) in entries {
            assert!(i < n && j < n, "pattern entry ({i}, {j}) outside {n}×{n}");
            cols[j].push(i);
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(&c);
            col_ptr.push(row_idx.len());
        }
        Pattern { n, col_ptr, row_idx }
    }

    /// Dimension n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Position of entry (i, j) in the value array, if it is in the pattern.
    pub fn position(&self, i: usize, j: usize) -> Option<usize> {
        let (a, b) = (self.col_ptr[j], self.col_ptr[j + 1]);
        self.row_idx[a..b].binary_search(&i).ok().map(|k| a + k)
    }

    /// Column pointers (length n + 1).
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// Row indices (length nnz).
    pub fn row_idx(&self) -> &[usize] {
        &self.row_idx
    }

    /// The pattern as a faer symbolic matrix.
    pub fn symbolic(&self) -> SymbolicSparseColMat<usize> {
        SymbolicSparseColMat::new_checked(self.n, self.n, self.col_ptr.clone(), None, self.row_idx.clone())
    }

    /// y += A·x for values `a` on this pattern.
    ///
    /// The hottest loop of the eigensolvers (every M- and K-product): the slices are cut to their lengths once,
    /// so that the inner loop over a column is the row index, the value and one unchecked update of y.
    ///
    /// # Panics
    /// When `a` is shorter than nnz or `x`, `y` shorter than n.
    pub fn mul_add<T>(&self, a: &[T], x: &[T], y: &mut [T])
    where
        T: Copy + std::ops::Mul<Output = T> + std::ops::AddAssign,
    {
        let nnz = self.row_idx.len();
        let (a, rows, x, y) = (&a[..nnz], &self.row_idx[..], &x[..self.n], &mut y[..self.n]);
        for (w, &xj) in self.col_ptr.windows(2).zip(x) {
            let (start, end) = (w[0], w[1]);
            for (&i, &v) in rows[start..end].iter().zip(&a[start..end]) {
                debug_assert!(i < y.len());
                // SAFETY: every row index is below n (`Pattern::new` asserts it, and the fields are private),
                // and y has been cut to length n above.
                unsafe { *y.get_unchecked_mut(i) += v * xj };
            }
        }
    }

    /// Dense copy (row-major `Vec<Vec<f64>>` is avoided: returns a faer `Mat`).
    pub fn to_dense(&self, a: &[f64]) -> faer::Mat<f64> {
        let mut m = faer::Mat::<f64>::zeros(self.n, self.n);
        for j in 0..self.n {
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                m[(self.row_idx[p], j)] = a[p];
            }
        }
        m
    }

    /// Frobenius norm of values `a` on this pattern.
    pub fn frobenius(&self, a: &[f64]) -> f64 {
        a.iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_duplicates_and_adds_diagonal() {
        let p = Pattern::new(3, [(0, 1), (1, 0), (0, 1), (2, 0)]);
        assert_eq!(p.nnz(), 3 + 3);
        assert!(p.position(0, 1).is_some());
        assert!(p.position(2, 0).is_some());
        assert!(p.position(1, 2).is_none());
        let a: Vec<f64> = (0..p.nnz()).map(|k| k as f64 + 1.0).collect();
        let mut y = vec![0.0; 3];
        p.mul_add(&a, &[1.0, 1.0, 1.0], &mut y);
        let d = p.to_dense(&a);
        for i in 0..3 {
            let row: f64 = (0..3).map(|j| d[(i, j)]).sum();
            assert_eq!(row, y[i]);
        }
    }
}
