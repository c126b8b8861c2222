//! Small dense helpers: a deterministic random generator for starting vectors, diagonal balancing, and the
//! in-place change of basis of a tall matrix that the eigensolvers' restarts and lifts share.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;

/// xorshift64* generator: deterministic starting vectors make every run reproducible.
pub struct XorShift(u64);

impl XorShift {
    /// A generator from a non-zero seed.
    pub fn new(seed: u64) -> Self {
        XorShift(seed.max(1))
    }

    /// Uniform in (−1, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A vector of n values in (−1, 1).
    pub fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next_f64()).collect()
    }
}

/// Diagonal balancing (LAPACK gebal without permutations, Parlett–Reinsch): returns B = D⁻¹AD and d.
///
/// faer's `eigen()` does not balance; without it eigenvalues of badly scaled matrices lose digits.
pub fn balance(a: &Mat<f64>) -> (Mat<f64>, Vec<f64>) {
    let n = a.nrows();
    let mut b = a.clone();
    let mut d = vec![1.0f64; n];
    for _sweep in 0..100 {
        let mut done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0f64, 0.0f64);
            for j in 0..n {
                if j != i {
                    c += b[(j, i)].abs();
                    r += b[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0f64;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * s {
                done = false;
                d[i] *= f;
                for j in 0..n {
                    b[(i, j)] /= f;
                    b[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    (b, d)
}

/// Rows per block of [`right_multiply_in_place`]: each output row depends on its own row only, so any blocking
/// gives the same bits; a small one keeps the copies small (1024 × 400 values, 3.3 MB per task, for the
/// damped projection's largest basis) [-].
const IN_PLACE_ROWS: usize = 1024;

/// T ← T·W in place for T (n × b, column-major) and W (b × c), c ≤ b: the first c columns of `t` hold the
/// product afterwards. One block of [`IN_PLACE_ROWS`] rows at a time (in parallel), each through a copy of its
/// rows, so the work space is IN_PLACE_ROWS·b per task instead of a second n × c array.
pub(crate) fn right_multiply_in_place(t: &mut [f64], n: usize, b: usize, w: MatRef<'_, f64>) {
    let c = w.ncols();
    debug_assert!(c <= b && w.nrows() == b);
    let mut rest = MatMut::from_column_major_slice_mut(&mut t[..n * b], n, b);
    let mut views = Vec::new();
    for k in 0..n.div_ceil(IN_PLACE_ROWS) {
        let len = IN_PLACE_ROWS.min(n - k * IN_PLACE_ROWS);
        let (top, bottom) = rest.split_at_row_mut(len);
        views.push(top);
        rest = bottom;
    }
    views.into_par_iter().for_each(|mut v| {
        let rows = v.as_ref().to_owned();
        matmul(v.as_mut().subcols_mut(0, c), Accum::Replace, rows.as_ref(), w, 1.0, Par::Seq);
    });
}
