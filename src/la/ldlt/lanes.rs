//! [`SymmetricLdlt`]'s factorisation and checked solve for [`LANES`] matrices of one pattern at once, lane by
//! lane in the innermost statements.
//!
//! The up-looking factorisation and the triangular solves are chains of dependent complex operations (each
//! pivot divides by the one before it on a chain-like train), so one matrix at a time leaves the core waiting
//! on the latency of each division. Several frequencies of a sweep share the pattern and the symbolic analysis;
//! interleaving them gives the core independent work. The lanes are stored with their real and imaginary parts
//! apart ([`Lane`]), so that one operation on every lane is one vector instruction rather than a shuffle per
//! complex product. Every lane runs exactly the scalar code's operations in the scalar code's order, so each
//! lane's factors, solution and backward error are the scalar ones to the last bit (a test).

use super::{Symbolic, SymmetricLdlt, growth_bound};
use crate::la::Pattern;
use faer::c64;
use std::ops::{AddAssign, Mul, MulAssign, SubAssign};

/// Matrices factored together [-].
pub const LANES: usize = 4;

/// [`LANES`] complex numbers, one per matrix of a group, real and imaginary parts apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lane {
    /// The real parts.
    pub re: [f64; LANES],
    /// The imaginary parts.
    pub im: [f64; LANES],
}

impl Lane {
    /// Zero in every lane.
    pub const ZERO: Lane = Lane { re: [0.0; LANES], im: [0.0; LANES] };

    /// The number of lane `l`.
    #[inline(always)]
    pub fn get(&self, l: usize) -> c64 {
        c64::new(self.re[l], self.im[l])
    }

    /// Set lane `l` to `z`.
    #[inline(always)]
    pub fn set(&mut self, l: usize, z: c64) {
        self.re[l] = z.re;
        self.im[l] = z.im;
    }

    /// |z|² per lane, as `c64::norm_sqr`.
    #[inline(always)]
    fn norm_sqr(&self) -> [f64; LANES] {
        std::array::from_fn(|l| self.re[l] * self.re[l] + self.im[l] * self.im[l])
    }

    /// |Re z| + |Im z| per lane (the scalar code's `abs1`).
    #[inline(always)]
    fn abs1(&self) -> [f64; LANES] {
        std::array::from_fn(|l| self.re[l].abs() + self.im[l].abs())
    }
}

/// The complex product per lane, as `c64`'s: (ac − bd) + i(ad + bc).
impl Mul for Lane {
    type Output = Lane;
    #[inline(always)]
    fn mul(self, o: Lane) -> Lane {
        let mut out = Lane::ZERO;
        for l in 0..LANES {
            out.re[l] = self.re[l] * o.re[l] - self.im[l] * o.im[l];
            out.im[l] = self.re[l] * o.im[l] + self.im[l] * o.re[l];
        }
        out
    }
}

impl MulAssign for Lane {
    #[inline(always)]
    fn mul_assign(&mut self, o: Lane) {
        *self = *self * o;
    }
}

impl AddAssign for Lane {
    #[inline(always)]
    fn add_assign(&mut self, o: Lane) {
        for l in 0..LANES {
            self.re[l] += o.re[l];
            self.im[l] += o.im[l];
        }
    }
}

impl SubAssign for Lane {
    #[inline(always)]
    fn sub_assign(&mut self, o: Lane) {
        for l in 0..LANES {
            self.re[l] -= o.re[l];
            self.im[l] -= o.im[l];
        }
    }
}

/// [`super::inverse`] per lane: 1/d and whether it is a finite non-zero number (else the lane's inverse is 0).
#[inline(always)]
fn inverse(d: &Lane) -> (Lane, [bool; LANES]) {
    let mut inv = Lane::ZERO;
    let mut ok = [false; LANES];
    let n2 = d.norm_sqr();
    for l in 0..LANES {
        let s = 1.0 / n2[l];
        let (re, im) = (d.re[l] * s, -d.im[l] * s);
        // without short-circuits: no branch per lane
        ok[l] = s.is_finite() & (s > 0.0) & re.is_finite() & im.is_finite();
        (inv.re[l], inv.im[l]) = if ok[l] { (re, im) } else { (0.0, 0.0) };
    }
    (inv, ok)
}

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
            l_val: vec![Lane::ZERO; nnz_l],
            d: vec![Lane::ZERO; n],
            d_inv: vec![Lane::ZERO; n],
            y: vec![Lane::ZERO; n],
            work: vec![Lane::ZERO; n],
            residual: vec![Lane::ZERO; n],
            norm: [0.0; LANES],
            bound: [f64::INFINITY; LANES],
            ok: [false; LANES],
            symbolic: s,
        }
    }

    /// Per lane, whether `values` on the pattern are exactly symmetric (as [`SymmetricLdlt::is_symmetric`]).
    pub fn symmetric(&self, values: &[Lane]) -> [bool; LANES] {
        let mut sym = [true; LANES];
        for &(p, q) in &self.symbolic.mirror {
            for l in 0..LANES {
                sym[l] &= values[p].re[l] == values[q].re[l] && values[p].im[l] == values[q].im[l];
            }
        }
        sym
    }

    /// Factor the [`LANES`] symmetric matrices with `values` on the pattern; returns per lane whether it met no
    /// zero or non-finite pivot (a lane that did must be solved by the scalar path).
    pub fn factor(&mut self, values: &[Lane]) -> [bool; LANES] {
        let s = &*self.symbolic;
        let cp = self.pattern.col_ptr();
        // ‖Z‖∞ by columns, summed in the scalar order
        let mut norm = [0.0f64; LANES];
        for j in 0..s.n {
            let mut col = [0.0f64; LANES];
            for v in &values[cp[j]..cp[j + 1]] {
                let a = v.abs1();
                for l in 0..LANES {
                    col[l] += a[l];
                }
            }
            for l in 0..LANES {
                norm[l] = norm[l].max(col[l]);
            }
        }
        self.norm = norm;
        let mut growth = [0.0f64; LANES];
        let mut row_max = 0usize;
        let mut ok = [true; LANES];
        for k in 0..s.n {
            for q in s.a_ptr[k]..s.a_ptr[k + 1] {
                self.y[s.a_row[q]] += values[s.a_pos[q]];
            }
            let mut dk = self.y[k];
            self.y[k] = Lane::ZERO;
            let mut grow = [0.0f64; LANES];
            row_max = row_max.max(s.r_ptr[k + 1] - s.r_ptr[k]);
            for t in s.r_ptr[k]..s.r_ptr[k + 1] {
                let (i, pos) = (s.r_col[t], s.r_pos[t]);
                let yi = self.y[i];
                self.y[i] = Lane::ZERO;
                for p in s.l_ptr[i]..pos {
                    let r = s.l_idx[p];
                    self.y[r] -= self.l_val[p] * yi;
                }
                let lki = yi * self.d_inv[i];
                dk -= lki * yi;
                let (n2, a) = (lki.norm_sqr(), self.d[i].abs1());
                for l in 0..LANES {
                    grow[l] += n2[l] * a[l];
                }
                self.l_val[pos] = lki;
            }
            let (inv, fine) = inverse(&dk);
            let a = dk.abs1();
            for l in 0..LANES {
                ok[l] &= fine[l];
                growth[l] = growth[l].max(grow[l] + a[l]);
            }
            self.d_inv[k] = inv;
            self.d[k] = dk;
        }
        if ok.iter().any(|o| !o) {
            // a failed lane may leave non-finite values behind; the work rows must start at zero
            self.y.iter_mut().for_each(|v| *v = Lane::ZERO);
        }
        for l in 0..LANES {
            self.bound[l] = growth_bound(s, row_max, growth[l], self.norm[l]);
        }
        self.ok = ok;
        ok
    }

    /// Solve each lane's Z·x = b in place (as [`SymmetricLdlt::solve_checked`]) with the factors of the last
    /// [`LdltLanes::factor`] of `values`, and return each lane's backward error [-] (∞ for a lane whose
    /// factorisation failed). The a-priori bound settles a lane without its residual when it is at most
    /// `skip_below`; a lane whose backward error exceeds `accept` keeps its b (for the scalar path to solve again).
    pub fn solve_checked(
        &mut self,
        values: &[Lane],
        b: &mut [&mut [c64]; LANES],
        skip_below: f64,
        accept: f64,
    ) -> [f64; LANES] {
        let s = &*self.symbolic;
        let x = &mut self.work;
        for k in 0..s.n {
            let pk = s.perm[k];
            for l in 0..LANES {
                x[k].set(l, b[l][pk]);
            }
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
        let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
        // the lanes whose bound does not settle them get the residual r = b − Z·x, in the original ordering with
        // x still in the pivot ordering, all of them in one pass (each lane's operations in the scalar order)
        let measured: [bool; LANES] = std::array::from_fn(|l| self.ok[l] && self.bound[l] > skip_below);
        let mut bnorm = [0.0f64; LANES];
        let mut xnorm = [0.0f64; LANES];
        let mut rnorm = [0.0f64; LANES];
        let mut finite = [true; LANES];
        if measured.iter().any(|&m| m) {
            let r = &mut self.residual;
            for (i, ri) in r.iter_mut().enumerate() {
                for l in 0..LANES {
                    ri.set(l, b[l][i]);
                }
                let a = ri.abs1();
                for l in 0..LANES {
                    bnorm[l] = bnorm[l].max(a[l]);
                }
            }
            for j in 0..s.n {
                let xj = x[s.perm_inv[j]];
                let a = xj.abs1();
                for l in 0..LANES {
                    xnorm[l] = xnorm[l].max(a[l]);
                    finite[l] &= xj.re[l].is_finite() & xj.im[l].is_finite();
                }
                for p in cp[j]..cp[j + 1] {
                    r[ri[p]] -= values[p] * xj;
                }
            }
            for v in r.iter() {
                let a = v.abs1();
                for l in 0..LANES {
                    rnorm[l] = rnorm[l].max(a[l]);
                }
            }
        }
        let mut out = [f64::INFINITY; LANES];
        for l in 0..LANES {
            if !self.ok[l] {
                continue;
            }
            out[l] = if !measured[l] {
                if x.iter().all(|v| v.re[l].is_finite() && v.im[l].is_finite()) { self.bound[l] } else { f64::INFINITY }
            } else {
                let denom = self.norm[l] * xnorm[l] + bnorm[l];
                if !(finite[l] && rnorm[l].is_finite() && xnorm[l].is_finite()) || denom == 0.0 {
                    f64::INFINITY
                } else {
                    rnorm[l] / denom
                }
            };
            if out[l] <= accept {
                for k in 0..s.n {
                    b[l][s.perm[k]] = x[k].get(l);
                }
            }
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
        let mut values = vec![Lane::ZERO; pattern.nnz()];
        for (p, v) in values.iter_mut().enumerate() {
            for l in 0..LANES {
                v.set(l, zs[l][p]);
            }
        }
        assert_eq!(lanes_symmetric(&scalar, &values), [true; LANES]);
        for skip in [0.0, 1.0] {
            let mut lanes = LdltLanes::new(&scalar);
            let ok = lanes.factor(&values);
            let mut xs: Vec<Vec<c64>> = vec![b.clone(); LANES];
            let mut it = xs.iter_mut();
            let mut xv: [&mut [c64]; LANES] = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
            let be = lanes.solve_checked(&values, &mut xv, skip, f64::INFINITY);
            for l in 0..LANES {
                let mut one = scalar.share_symbolic();
                let factored = one.factor(&zs[l]);
                assert_eq!(ok[l], factored.is_ok(), "lane {l}");
                if factored.is_err() {
                    assert!(be[l].is_infinite());
                    assert_eq!(xv[l], b.as_slice(), "a failed lane keeps its right-hand side");
                    continue;
                }
                assert_eq!(lanes.d.iter().map(|d| d.get(l)).collect::<Vec<_>>(), one.d, "lane {l}");
                let mut x = b.clone();
                let want = one.solve_checked(&mut x, skip).unwrap();
                assert_eq!(be[l].to_bits(), want.to_bits(), "lane {l}, skip {skip}");
                assert_eq!(xv[l], x.as_slice(), "lane {l}");
            }
            // a lane above `accept` keeps b: with nothing accepted, every right-hand side is left as it was
            let mut xs: Vec<Vec<c64>> = vec![b.clone(); LANES];
            let mut it = xs.iter_mut();
            let mut xv: [&mut [c64]; LANES] = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
            let be = lanes.solve_checked(&values, &mut xv, skip, -1.0);
            for l in 0..LANES {
                assert!(be[l] >= 0.0, "lane {l}");
                assert_eq!(xv[l], b.as_slice(), "lane {l} kept its right-hand side");
            }
        }
        // a right-hand side with a NaN: its solution is never accepted, in either branch, and b is kept
        let mut nan_b = b.clone();
        nan_b[3] = c64::new(f64::NAN, 0.0);
        for skip in [0.0, 1.0] {
            let mut lanes = LdltLanes::new(&scalar);
            lanes.factor(&values);
            let mut xs: Vec<Vec<c64>> = vec![nan_b.clone(); LANES];
            let mut it = xs.iter_mut();
            let mut xv: [&mut [c64]; LANES] = std::array::from_fn(|_| it.next().unwrap().as_mut_slice());
            let be = lanes.solve_checked(&values, &mut xv, skip, 1e-14);
            for l in 0..LANES {
                assert!(be[l].is_infinite(), "lane {l}, skip {skip}: {}", be[l]);
                assert!(xv[l][3].re.is_nan() && xv[l][0] == nan_b[0], "lane {l} kept its right-hand side");
            }
        }
        // a lane made unsymmetric is reported so, the others not
        values[scalar.symbolic.mirror[0].0].re[1] += 1.0;
        assert_eq!(lanes_symmetric(&scalar, &values), std::array::from_fn(|l| l != 1));
    }

    fn lanes_symmetric(scalar: &SymmetricLdlt, values: &[Lane]) -> [bool; LANES] {
        LdltLanes::new(scalar).symmetric(values)
    }
}
