//! Continuous output: the collocation polynomial of the last accepted step.
//!
//! Radau IIA is a collocation method: the stages are the values at $t_n + c_i h$ of the cubic
//! $u(t)$ with $u(t_n) = x_n$ and $E\,u'(t_n + c_i h) = f(t_n + c_i h, u(t_n + c_i h))$.
//! In Newton form about the step end $t_{n+1}$, with $s = (t - t_{n+1})/h \in [-1, 0]$,
//!
//! $$ u(t) = x_{n+1} + s\,\big(d_1 + (s - c_2 + 1)\,(d_2 + (s - c_1 + 1)\,d_3)\big), $$
//!
//! where $d_1, d_2, d_3$ are divided differences of the stage increments $z_i = u(t_n + c_i h) -
//! x_n$ (RADAU5's `CONT` array). $u$ interpolates the step to $O(h^{4})$ locally (stage order 3)
//! and is also the predictor for the next step's Newton iteration.

use super::tableau::{C1, C1M1, C1MC2, C2, C2M1};

/// The cubic of the last step.
#[derive(Debug, Clone)]
pub(crate) struct DenseOutput {
    n: usize,
    /// [x_{n+1}, d1, d2, d3], each of length n.
    cont: Vec<f64>,
    /// Step end the polynomial is expanded about, s.
    pub t_ref: f64,
    /// Step size of the polynomial, s.
    pub h_ref: f64,
    /// Valid range [t_left, t_right] (t_right < t_ref after a terminal event).
    pub t_left: f64,
    pub t_right: f64,
    pub valid: bool,
}

impl DenseOutput {
    pub fn new(n: usize) -> Self {
        Self { n, cont: vec![0.0; 4 * n], t_ref: 0.0, h_ref: 1.0, t_left: 0.0, t_right: 0.0, valid: false }
    }

    /// Builds the polynomial of the step [t_old, t_old + h] from x_{n+1} and the stage
    /// increments z1, z2, z3.
    pub fn update(&mut self, x_new: &[f64], z: [&[f64]; 3], t_old: f64, t_new: f64, h: f64) {
        let n = self.n;
        let (c0, rest) = self.cont.split_at_mut(n);
        let (d1, rest) = rest.split_at_mut(n);
        let (d2, d3) = rest.split_at_mut(n);
        c0.copy_from_slice(x_new);
        for i in 0..n {
            let (z1, z2, z3) = (z[0][i], z[1][i], z[2][i]);
            d1[i] = (z2 - z3) / C2M1;
            let ak = (z1 - z2) / C1MC2;
            let acont3 = (ak - z1 / C1) / C2;
            d2[i] = (ak - d1[i]) / C1M1;
            d3[i] = d2[i] - acont3;
        }
        self.t_ref = t_new;
        self.h_ref = h;
        self.t_left = t_old;
        self.t_right = t_new;
        self.valid = true;
    }

    /// Evaluates u(t) into `out` (no range check: also used to extrapolate the predictor).
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        let s = (t - self.t_ref) / self.h_ref;
        let (c0, rest) = self.cont.split_at(n);
        let (d1, rest) = rest.split_at(n);
        let (d2, d3) = rest.split_at(n);
        for i in 0..n {
            out[i] = c0[i] + s * (d1[i] + (s - C2M1) * (d2[i] + (s - C1M1) * d3[i]));
        }
    }

    /// Whether t lies in the valid range (with a round-off allowance).
    pub fn contains(&self, t: f64) -> bool {
        let slack = 4.0 * f64::EPSILON * self.t_left.abs().max(self.t_right.abs());
        self.valid && t >= self.t_left - slack && t <= self.t_right + slack
    }
}
