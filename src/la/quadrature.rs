//! Gauss–Legendre quadrature, the one rule every integral of torvib uses: the tapered spring's section
//! integrals, the oil's flow potential and the drive train's oil energy.
//!
//! The n-point rule integrates polynomials of degree 2n − 1 exactly; a composite rule on `panels` equal panels
//! converges as h^{2n} for smooth integrands.
//!
//! References: Abramowitz & Stegun, *Handbook of Mathematical Functions*, §25.4.29 (nodes and weights, table
//! 25.4); Golub & Welsch, *Calculation of Gauss quadrature rules*, Math. Comp. 23 (1969).

use std::sync::OnceLock;

/// Largest tabulated order (rules up to this order are computed once and kept).
pub const MAX_ORDER: usize = 32;

/// Nodes and weights (x_i, w_i) of the `n`-point Gauss–Legendre rule on [−1, 1], computed once per order.
///
/// # Panics
/// If `n` is 0 or above [`MAX_ORDER`] (a programming error: the orders are constants of the callers).
pub fn rule(n: usize) -> &'static [(f64, f64)] {
    static RULES: [OnceLock<Vec<(f64, f64)>>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];
    assert!((1..=MAX_ORDER).contains(&n), "Gauss–Legendre order {n} outside 1 … {MAX_ORDER}");
    RULES[n].get_or_init(|| legendre(n))
}

/// ∫_a^b f(x) dx by the `n`-point rule.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    composite(f, a, b, n, 1)
}

/// ∫_a^b f(x) dx by the `n`-point rule on `panels` equal panels.
pub fn composite(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize, panels: usize) -> f64 {
    let r = rule(n);
    let h = (b - a) / panels as f64;
    let mut s = 0.0;
    for k in 0..panels {
        let mid = a + (k as f64 + 0.5) * h;
        s += r.iter().map(|&(x, w)| w * f(mid + 0.5 * h * x)).sum::<f64>();
    }
    0.5 * h * s
}

/// The roots of P_n by Newton from Tricomi's estimate, the weights 2/((1 − x²)P_n'(x)²) (A&S 25.4.29).
fn legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, d) = legendre_and_derivative(n, x);
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
                    break;
                }
            }
            // the weight from the derivative at the converged root
            let dp = legendre_and_derivative(n, x).1;
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// P_n(x) and P_n'(x) by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_match_the_tabulated_nodes_and_weights() {
        // Abramowitz & Stegun table 25.4: n = 8 and n = 16, the largest node and its weight
        let r8 = rule(8);
        assert!((r8[7].0 - 0.960_289_856_497_536_3).abs() < 1e-15 && (r8[7].1 - 0.101_228_536_290_376_3).abs() < 1e-15);
        let r16 = rule(16);
        assert!((r16[15].0 - 0.989_400_934_991_649_9).abs() < 1e-15);
        assert!((r16[15].1 - 0.027_152_459_411_754_1).abs() < 1e-15);
        assert!((r16[8].0 - 0.095_012_509_837_637_44).abs() < 1e-15);
        for n in 1..=MAX_ORDER {
            let r = rule(n);
            assert_eq!(r.len(), n);
            assert!((r.iter().map(|p| p.1).sum::<f64>() - 2.0).abs() < 1e-14, "weights of order {n}");
        }
    }

    #[test]
    fn the_n_point_rule_is_exact_to_degree_2n_minus_1_and_not_beyond() {
        for n in [1, 3, 8, 16] {
            for d in 0..=(2 * n - 1) {
                // ∫_{-1}^{2} x^d dx = (2^{d+1} − (−1)^{d+1})/(d + 1)
                let exact = (2f64.powi(d as i32 + 1) - (-1f64).powi(d as i32 + 1)) / (d as f64 + 1.0);
                let got = integrate(|x| x.powi(d as i32), -1.0, 2.0, n);
                assert!((got - exact).abs() <= 1e-13 * exact.abs().max(1.0), "n = {n}, degree {d}: {got} vs {exact}");
            }
            let d = 2 * n;
            let exact = (2f64.powi(d as i32 + 1) + 1.0) / (d as f64 + 1.0);
            assert!((integrate(|x| x.powi(d as i32), -1.0, 2.0, n) - exact).abs() > 1e-13 * exact, "n = {n}");
        }
    }

    #[test]
    fn the_composite_rule_converges_at_order_2n() {
        // ∫_0^1 e^{3x} dx = (e³ − 1)/3; the 2-point rule's error falls 2⁴ = 16 times per halving of h
        let exact = (3f64.exp() - 1.0) / 3.0;
        let e = |panels| (composite(|x| (3.0 * x).exp(), 0.0, 1.0, 2, panels) - exact).abs();
        let order = (e(8) / e(16)).log2();
        assert!((order - 4.0).abs() < 0.05, "observed order {order}");
    }
}
