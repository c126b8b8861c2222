//! [`SymmetricLdlt`]'s factorisation and checked solve for [`LANES`] matrices of one pattern at once, lane by
//! lane in the innermost statements.
//!
//! The up-looking factorisation and the triangular solves are chains of dependent complex operations (each
//! pivot divides by the one before it on a chain-like train), so one matrix at a time leaves the core waiting
//! on the latency of each division. Several frequencies of a sweep share the pattern and the symbolic analysis;
//! interleaving them gives the core independent work. Every lane runs exactly the scalar code's operations in
//! the scalar code's order, so each lane's factors, solution and backward error are the scalar ones to the
//! last bit (a test).

use super::{Symbolic, SymmetricLdlt, abs1, inverse};
use crate::la::Pattern;
use faer::c64;

/// Matrices factored together [-].
pub const LANES: usize = 4;

type Lane = [c64; LANES];

const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// The numeric storage of [`LANES`] factorisations sharing a [`SymmetricLdlt`]'s symbolic analysis.
#[derive(Debug)]
pub struct LdltLanes {
    pattern: Pattern,
    symbolic: std::sync::Arc<Symbolic>,
    l_val: Vec<Lane>,
    d: Vec<Lane>,
    d_inv: Vec<Lane>,
    y: Vec<Lane>,
    work: Vec<Lane>,
    residual: Vec<Lane>,
    norm: [f64; LANES],
    bound: [f64; LANES],
    /// Per lane: the factorisation met no zero or non-finite pivot.
    ok: [bool; LANES],
}

impl LdltLanes {
    /// Storage for [`LANES`] factorisations of `scalar`'s pattern.
    pub fn new(scalar: &SymmetricLdlt) -> Self {
        let s = scalar.symbolic.clone();
        let (n, nnz_l) = (s.n, s.l_ptr[s.n]);
        LdltLanes {
            pattern: scalar.pattern.clone(),
            l_val: vec![[ZERO; LANES]; nnz_l],
            d: vec![[ZERO; LANES]; n],
            d_inv: vec![[ZERO; LANES]; n],
            y: vec![[ZERO; LANES]; n],
            work: vec![[ZERO; LANES]; n],
            residual: vec![[ZERO; LANES]; n],
            norm: [0.0; LANES],
            bound: [f64::INFINITY; LANES],
            ok: [false; LANES],
            symbolic: s,
        }
    }

    /// Factor the [`LANES`] symmetric matrices with `values` on the pattern; returns per lane whether it met no
    /// zero or non-finite pivot (a lane that did must be solved by the scalar path).
    pub fn factor(&mut self, values: &[&[c64]; LANES]) -> [bool; LANES] {
        let s = &*self.symbolic;
        let cp = self.pattern.col_ptr();
        for (l, v) in values.iter().enumerate() {
            self.norm[l] =
                (0..s.n).map(|j| v[cp[j]..cp[j + 1]].iter().map(|x| abs1(*x)).sum::<f64>()).fold(0.0, f64::max);
        }
        let mut growth = [0.0f64; LANES];
        let mut row_max = 0usize;
        let mut ok = [true; LANES];
        for k in 0..s.n {
            for q in s.a_ptr[k]..s.a_ptr[k + 1] {
                let (r, p) = (s.a_row[q], s.a_pos[q]);
                for l in 0..LANES {
                    self.y[r][l] += values[l][p];
                }
            }
            let mut dk = self.y[k];
            self.y[k] = [ZERO; LANES];
            let mut grow = [0.0f64; LANES];
            row_max = row_max.max(s.r_ptr[k + 1] - s.r_ptr[k]);
            for t in s.r_ptr[k]..s.r_ptr[k + 1] {
                let (i, pos) = (s.r_col[t], s.r_pos[t]);
                let yi = self.y[i];
                self.y[i] = [ZERO; LANES];
                for p in s.l_ptr[i]..pos {
                    let r = s.l_idx[p];
                    for l in 0..LANES {
                        self.y[r][l] -= self.l_val[p][l] * yi[l];
                    }
                }
                for l in 0..LANES {
                    let lki = yi[l] * self.d_inv[i][l];
                    dk[l] -= lki * yi[l];
                    grow[l] += lki.norm_sqr() * abs1(self.d[i][l]);
                    self.l_val[pos][l] = lki;
                }
            }
            for l in 0..LANES {
                match inverse(dk[l]) {
                    Some(inv) => self.d_inv[k][l] = inv,
                    None => {
                        ok[l] = false;
                        self.d_inv[k][l] = ZERO;
                    }
                }
                growth[l] = growth[l].max(grow[l] + abs1(dk[l]));
            }
            self.d[k] = dk;
        }
        if ok.iter().any(|o| !o) {
            // a failed lane may leave non-finite values behind; the work rows must start at zero
            self.y.iter_mut().for_each(|v| *v = [ZERO; LANES]);
        }
        let w = (row_max + 2) as f64;
        let col_max = (0..s.n).map(|j| s.l_ptr[j + 1] - s.l_ptr[j]).max().unwrap_or(0) as f64;
        for l in 0..LANES {
            let bound = 8.0 * w * (w + col_max) * f64::EPSILON * growth[l] / self.norm[l];
            self.bound[l] = if bound.is_finite() { bound } else { f64::INFINITY };
        }
        self.ok = ok;
        ok
    }

    /// Solve each lane's Z·x = b in place (as [`SymmetricLdlt::solve_checked`]) with the factors of the last
    /// [`LdltLanes::factor`] of `values`, and return each lane's backward error (∞ for a lane whose factorisation
    /// failed) [-].
    pub fn solve_checked(
        &mut self,
        values: &[&[c64]; LANES],
        b: &mut [&mut [c64]; LANES],
        skip_below: f64,
    ) -> [f64; LANES] {
        let s = &*self.symbolic;
        let x = &mut self.work;
        for k in 0..s.n {
            for l in 0..LANES {
                x[k][l] = b[l][s.perm[k]];
            }
        }
        for j in 0..s.n {
            let xj = x[j];
            for p in s.l_ptr[j]..s.l_ptr[j + 1] {
                let r = s.l_idx[p];
                for l in 0..LANES {
                    x[r][l] -= self.l_val[p][l] * xj[l];
                }
            }
        }
        for j in 0..s.n {
            for l in 0..LANES {
                x[j][l] *= self.d_inv[j][l];
            }
        }
        for j in (0..s.n).rev() {
            let mut xj = x[j];
            for p in s.l_ptr[j]..s.l_ptr[j + 1] {
                let r = s.l_idx[p];
                for l in 0..LANES {
                    xj[l] -= self.l_val[p][l] * x[r][l];
                }
            }
            x[j] = xj;
        }
        let mut out = [f64::INFINITY; LANES];
        let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
        // the lanes whose bound does not settle them get the residual r = b − Z·x, in the original ordering with
        // x still in the pivot ordering, all of them in one pass (each lane's operations in the scalar order)
        let measured: [bool; LANES] = std::array::from_fn(|l| self.ok[l] && self.bound[l] > skip_below);
        let mut bnorm = [0.0f64; LANES];
        let mut xnorm = [0.0f64; LANES];
        if measured.iter().any(|&m| m) {
            let r = &mut self.residual;
            for (i, ri) in r.iter_mut().enumerate() {
                for l in 0..LANES {
                    ri[l] = b[l][i];
                    bnorm[l] = bnorm[l].max(abs1(b[l][i]));
                }
            }
            for j in 0..s.n {
                let xj = x[s.perm_inv[j]];
                for l in 0..LANES {
                    xnorm[l] = xnorm[l].max(abs1(xj[l]));
                }
                for p in cp[j]..cp[j + 1] {
                    let row = &mut r[ri[p]];
                    for l in 0..LANES {
                        row[l] -= values[l][p] * xj[l];
                    }
                }
            }
        }
        for l in 0..LANES {
            if !self.ok[l] {
                continue;
            }
            for k in 0..s.n {
                b[l][s.perm[k]] = x[k][l];
            }
            if !measured[l] {
                out[l] = if x.iter().all(|v| v[l].re.is_finite() && v[l].im.is_finite()) {
                    self.bound[l]
                } else {
                    f64::INFINITY
                };
                continue;
            }
            let rnorm = self.residual.iter().map(|v| abs1(v[l])).fold(0.0, f64::max);
            let denom = self.norm[l] * xnorm[l] + bnorm[l];
            out[l] = if !(rnorm.is_finite() && xnorm[l].is_finite()) || denom == 0.0 {
                f64::INFINITY
            } else {
                rnorm / denom
            };
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tree of the scalar test at `LANES` frequencies, one of them singular (a zero pivot): each regular
    /// lane's factors, solution and backward error are the scalar ones bit for bit, in both solve branches
    /// (the a-priori bound and the measured residual), and the singular lane is reported failed.
    #[test]
    fn every_lane_is_the_scalar_factorisation_and_solve_to_the_bit() {
        let matrix = |w: f64, singular: bool| {
            let (_, mut z) = crate::la::ldlt::tests::tree(w);
            if singular {
                // a free-free train without damping at ω = 0: the last pivot is zero
                z.iter_mut().for_each(|v| v.im = 0.0);
            }
            z
        };
        let pattern = crate::la::ldlt::tests::tree(0.0).0;
        let n = pattern.n();
        let zs: Vec<Vec<c64>> = (0..LANES).map(|l| matrix(if l == 2 { 0.0 } else { 1.0 + l as f64 }, l == 2)).collect();
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0 + i as f64, -(i as f64))).collect();
        let scalar = SymmetricLdlt::new(&pattern).unwrap().unwrap();
        for skip in [0.0, 1.0] {
            let mut lanes = LdltLanes::new(&scalar);
            let views: [&[c64]; LANES] = std::array::from_fn(|l| zs[l].as_slice());
            let ok = lanes.factor(&views);
            let mut xs: Vec<Vec<c64>> = vec![b.clone(); LANES];
            let mut it = xs.iter_mut();
            let mut xv: [&mut [c64]; LANES] = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
            let be = lanes.solve_checked(&views, &mut xv, skip);
            for l in 0..LANES {
                let mut one = scalar.share_symbolic();
                let factored = one.factor(&zs[l]);
                assert_eq!(ok[l], factored.is_ok(), "lane {l}");
                if factored.is_err() {
                    assert!(be[l].is_infinite());
                    continue;
                }
                assert_eq!(lanes.d.iter().map(|d| d[l]).collect::<Vec<_>>(), one.d, "lane {l}");
                let mut x = b.clone();
                let want = one.solve_checked(&mut x, skip).unwrap();
                assert_eq!(be[l].to_bits(), want.to_bits(), "lane {l}, skip {skip}");
                assert_eq!(xv[l], x.as_slice(), "lane {l}");
            }
        }
    }
}
