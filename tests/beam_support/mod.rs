//! Helpers shared by the `beam_*` tests: reference data readers, Gauss–Legendre quadrature and
//! the Hurwitz zeta function (independent of the code under test).
#![allow(dead_code)] // each test file uses a subset

use torvib::coupling::hydraulic::beam::{Dof, DofKind};

/// (n, β_nL) from the mpmath roots of cosh x cos x = 1 (tests/data/beam/make_reference.py).
pub fn reference_roots() -> Vec<(usize, f64)> {
    parse(include_str!("../data/beam/free_free_roots.csv")).map(|r| (r[0] as usize, r[1])).collect()
}

/// (n, ε_n = β_nL − (2n+1)π/2), mpmath.
pub fn reference_offsets() -> Vec<(usize, f64)> {
    parse(include_str!("../data/beam/free_free_offsets.csv")).map(|r| (r[0] as usize, r[1])).collect()
}

/// One row of the mpmath textbook mode shapes: derivatives with respect to s = x/L.
pub struct ShapeRow {
    pub mode: usize,
    pub s: f64,
    pub d: [f64; 4],
}

pub fn reference_shapes() -> Vec<ShapeRow> {
    parse(include_str!("../data/beam/free_free_shapes.csv"))
        .map(|r| ShapeRow { mode: r[0] as usize, s: r[1], d: [r[2], r[3], r[4], r[5]] })
        .collect()
}

fn parse(text: &str) -> impl Iterator<Item = Vec<f64>> + '_ {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("n,"))
        .map(|l| l.split(',').map(|v| v.trim().parse::<f64>().unwrap()).collect())
}

/// Nodes and weights of the `n`-point Gauss–Legendre rule on [−1, 1] (Newton on P_n).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        rule.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    rule
}

/// Quadrature points and weights on [a, b]: `panels` equal panels of an `order`-point rule.
pub fn composite_rule(a: f64, b: f64, panels: usize, order: usize) -> Vec<(f64, f64)> {
    let rule = gauss_legendre(order);
    let h = (b - a) / panels as f64;
    let mut out = Vec::with_capacity(panels * order);
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for &(x, w) in &rule {
            out.push((mid + 0.5 * h * x, 0.5 * h * w));
        }
    }
    out
}

/// Hurwitz zeta ζ(s, q) = Σ_{k≥0} (q + k)^{−s} for integer s ≥ 2, q > 0 (Euler–Maclaurin).
pub fn hurwitz_zeta(s: i32, q: f64) -> f64 {
    // B_2j / (2j)! for j = 1..7
    const B: [f64; 7] = [
        1.0 / 6.0 / 2.0,
        -1.0 / 30.0 / 24.0,
        1.0 / 42.0 / 720.0,
        -1.0 / 30.0 / 40320.0,
        5.0 / 66.0 / 3628800.0,
        -691.0 / 2730.0 / 479001600.0,
        7.0 / 6.0 / 87178291200.0,
    ];
    let k0 = 30usize;
    let mut sum: f64 = (0..k0).map(|k| (q + k as f64).powi(-s)).sum();
    let z = q + k0 as f64;
    let sf = s as f64;
    sum += z.powi(1 - s) / (sf - 1.0) + 0.5 * z.powi(-s);
    // Σ_j B_2j/(2j)! · s(s+1)…(s+2j−2) · z^{−s−2j+1}
    let mut rising = sf; // s(s+1)…(s+2j−2) for j = 1
    for (j, b) in B.iter().enumerate() {
        let j = j as i32 + 1;
        sum += b * rising * z.powi(-s - 2 * j + 1);
        rising *= (sf + (2 * j - 1) as f64) * (sf + (2 * j) as f64);
    }
    sum
}

/// max of |a|.
pub fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Response at `outputs` of a beam with `loads` plus the reactions of a clamp at `c`, with the
/// rigid motion removed so that w(c) = θ(c) = 0. `flexibility(outputs, loads)` is the free-free
/// elastic flexibility under test. The reactions (F_c, M_c) make the load system
/// self-equilibrated (ΣF = 0, Σ(F·x + M) = 0), so no inertia relief acts and G·f is the true
/// static deformation up to a rigid motion.
pub fn clamped(
    flexibility: impl Fn(&[Dof], &[Dof]) -> faer::Mat<f64>,
    c: f64,
    loads: &[(Dof, f64)],
    outputs: &[Dof],
) -> Vec<f64> {
    let force: f64 = loads.iter().filter(|(d, _)| d.kind == DofKind::Deflection).map(|(_, v)| v).sum();
    let moment: f64 = loads
        .iter()
        .map(|(d, v)| match d.kind {
            DofKind::Deflection => v * d.position,
            DofKind::Slope => *v,
        })
        .sum();
    let mut all: Vec<(Dof, f64)> = loads.to_vec();
    all.push((Dof::deflection(c), -force));
    all.push((Dof::slope(c), -(moment - force * c)));
    let load_dofs: Vec<Dof> = all.iter().map(|(d, _)| *d).collect();
    let mut out_dofs = outputs.to_vec();
    out_dofs.extend([Dof::deflection(c), Dof::slope(c)]);
    let g = flexibility(&out_dofs, &load_dofs);
    let resp: Vec<f64> = (0..out_dofs.len()).map(|i| (0..all.len()).map(|j| g[(i, j)] * all[j].1).sum()).collect();
    let (wc, tc) = (resp[outputs.len()], resp[outputs.len() + 1]);
    outputs
        .iter()
        .zip(&resp)
        .map(|(d, r)| match d.kind {
            DofKind::Deflection => r - wc - tc * (d.position - c),
            DofKind::Slope => r - tc,
        })
        .collect()
}
