//! The exact elastic flexibility against static solutions derived by hand, against the modal
//! series summed to thousands of modes, and the residual flexibility against the series tail.

mod beam_support;

use beam_support::{composite_rule, hurwitz_zeta, reference_roots};
use std::f64::consts::PI;
use torvib::coupling::hydraulic::beam::{BeamError, Dof, DofKind, FreeFreeBeam, MAX_MODES, Mode};

/// Steel-like spring: L = 0.23 m, EI = 412 N·m², ρA = 3.1 kg/m (values arbitrary, not 1).
fn spring() -> FreeFreeBeam {
    FreeFreeBeam::new(0.23, 412.0, 3.1).unwrap()
}

/// [`beam_support::clamped`] on the uniform beam's closed form.
fn clamped(beam: &FreeFreeBeam, c: f64, loads: &[(Dof, f64)], outputs: &[Dof]) -> Vec<f64> {
    beam_support::clamped(|o, l| beam.flexibility(o, l).unwrap(), c, loads, outputs)
}

/// Supports w(0) = w(L) = 0 (simply supported): remove the rigid motion through both ends.
fn simply_supported(beam: &FreeFreeBeam, loads: &[(Dof, f64)], outputs: &[Dof]) -> Vec<f64> {
    let l = beam.length();
    let force: f64 = loads.iter().filter(|(d, _)| d.kind == DofKind::Deflection).map(|(_, v)| v).sum();
    let moment: f64 = loads
        .iter()
        .map(|(d, v)| match d.kind {
            DofKind::Deflection => v * d.position,
            DofKind::Slope => *v,
        })
        .sum();
    // reactions R0 at 0 and RL at L: R0 + RL = −force, RL·L = −moment
    let rl = -moment / l;
    let r0 = -force - rl;
    let mut all = loads.to_vec();
    all.push((Dof::deflection(0.0), r0));
    all.push((Dof::deflection(l), rl));
    let load_dofs: Vec<Dof> = all.iter().map(|(d, _)| *d).collect();
    let mut out_dofs = outputs.to_vec();
    out_dofs.extend([Dof::deflection(0.0), Dof::deflection(l)]);
    let g = beam.flexibility(&out_dofs, &load_dofs).unwrap();
    let resp: Vec<f64> = (0..out_dofs.len()).map(|i| (0..all.len()).map(|j| g[(i, j)] * all[j].1).sum()).collect();
    let (w0, wl) = (resp[outputs.len()], resp[outputs.len() + 1]);
    outputs
        .iter()
        .zip(&resp)
        .map(|(d, r)| match d.kind {
            DofKind::Deflection => r - (w0 * (l - d.position) + wl * d.position) / l,
            DofKind::Slope => r - (wl - w0) / l,
        })
        .collect()
}

fn close(got: f64, exact: f64, what: &str) -> f64 {
    let rel = ((got - exact) / exact).abs();
    assert!(rel < 1e-13, "{what}: {got:e} vs {exact:e} (rel {rel:.1e})");
    rel
}

/// Cantilever clamped at x = 0: tip force P → w = PL³/3EI, θ = PL²/2EI; tip moment M →
/// w = ML²/2EI, θ = ML/EI; interior force at a → w(a) = Pa³/3EI, w(L) = Pa²(3L − a)/6EI;
/// interior moment at a → w(L) = Ma(2L − a)/2EI. Clamped at x = L instead, a force at 0
/// gives w(0) = PL³/3EI and θ(0) = −PL²/2EI.
#[test]
fn cantilever_from_free_free_flexibility() {
    let beam = spring();
    let (l, ei) = (beam.length(), beam.bending_stiffness());
    let (p, m, a) = (37.0, -5.5, 0.3 * l);
    let tip = [Dof::deflection(l), Dof::slope(l)];
    let mut worst = 0.0f64;

    let r = clamped(&beam, 0.0, &[(Dof::deflection(l), p)], &tip);
    worst = worst.max(close(r[0], p * l.powi(3) / (3.0 * ei), "tip force w"));
    worst = worst.max(close(r[1], p * l * l / (2.0 * ei), "tip force θ"));

    let r = clamped(&beam, 0.0, &[(Dof::slope(l), m)], &tip);
    worst = worst.max(close(r[0], m * l * l / (2.0 * ei), "tip moment w"));
    worst = worst.max(close(r[1], m * l / ei, "tip moment θ"));

    let outs = [Dof::deflection(a), Dof::deflection(l), Dof::slope(l)];
    let r = clamped(&beam, 0.0, &[(Dof::deflection(a), p)], &outs);
    worst = worst.max(close(r[0], p * a.powi(3) / (3.0 * ei), "force at a: w(a)"));
    worst = worst.max(close(r[1], p * a * a * (3.0 * l - a) / (6.0 * ei), "force at a: w(L)"));
    worst = worst.max(close(r[2], p * a * a / (2.0 * ei), "force at a: θ(L)"));

    let r = clamped(&beam, 0.0, &[(Dof::slope(a), m)], &outs);
    worst = worst.max(close(r[0], m * a * a / (2.0 * ei), "moment at a: w(a)"));
    worst = worst.max(close(r[1], m * a * (2.0 * l - a) / (2.0 * ei), "moment at a: w(L)"));
    worst = worst.max(close(r[2], m * a / ei, "moment at a: θ(L)"));

    let r = clamped(&beam, l, &[(Dof::deflection(0.0), p)], &[Dof::deflection(0.0), Dof::slope(0.0)]);
    worst = worst.max(close(r[0], p * l.powi(3) / (3.0 * ei), "clamp at L: w(0)"));
    worst = worst.max(close(r[1], -p * l * l / (2.0 * ei), "clamp at L: θ(0)"));
    println!("cantilever cases: max relative error {worst:.1e}");
}

/// Simply supported: force P at a (b = L − a) → w(a) = Pa²b²/3EIL, θ(0) = Pb(L² − b²)/6EIL,
/// θ(L) = −Pa(L² − a²)/6EIL, centre load PL³/48EI; end moment M at L → θ(L) = ML/3EI,
/// θ(0) = −ML/6EI.
#[test]
fn simply_supported_from_free_free_flexibility() {
    let beam = spring();
    let (l, ei) = (beam.length(), beam.bending_stiffness());
    let (p, m) = (-12.0, 3.25);
    let mut worst = 0.0f64;
    for a in [0.5 * l, 0.2 * l, 0.85 * l] {
        let b = l - a;
        let outs = [Dof::deflection(a), Dof::slope(0.0), Dof::slope(l)];
        let r = simply_supported(&beam, &[(Dof::deflection(a), p)], &outs);
        worst = worst.max(close(r[0], p * a * a * b * b / (3.0 * ei * l), "w(a)"));
        worst = worst.max(close(r[1], p * b * (l * l - b * b) / (6.0 * ei * l), "θ(0)"));
        worst = worst.max(close(r[2], -p * a * (l * l - a * a) / (6.0 * ei * l), "θ(L)"));
    }
    let r = simply_supported(&beam, &[(Dof::deflection(l / 2.0), p)], &[Dof::deflection(l / 2.0)]);
    worst = worst.max(close(r[0], p * l.powi(3) / (48.0 * ei), "centre"));
    let r = simply_supported(&beam, &[(Dof::slope(l), m)], &[Dof::slope(l), Dof::slope(0.0)]);
    worst = worst.max(close(r[0], m * l / (3.0 * ei), "end moment θ(L)"));
    worst = worst.max(close(r[1], -m * l / (6.0 * ei), "end moment θ(0)"));
    println!("simply supported cases: max relative error {worst:.1e}");
}

fn sample_dofs(l: f64) -> Vec<Dof> {
    Dof::pairs(&[0.0, 0.13 * l, 0.5 * l, 0.77 * l, l])
}

/// Maxwell–Betti reciprocity G = Gᵀ (the four kernel derivatives are coded separately), and
/// the mirror symmetry of the free-free beam: x → L − x flips the sign of slopes and moments.
#[test]
fn reciprocity_and_mirror_symmetry() {
    let beam = spring();
    let l = beam.length();
    let dofs = sample_dofs(l);
    let g = beam.flexibility(&dofs, &dofs).unwrap();
    let mirrored: Vec<Dof> = dofs.iter().map(|d| Dof { position: l - d.position, kind: d.kind }).collect();
    let gm = beam.flexibility(&mirrored, &mirrored).unwrap();
    let sign = |d: &Dof| if d.kind == DofKind::Slope { -1.0 } else { 1.0 };
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..dofs.len() {
        for j in 0..dofs.len() {
            let scale = (g[(i, i)] * g[(j, j)]).sqrt();
            worst.0 = worst.0.max((g[(i, j)] - g[(j, i)]).abs() / scale);
            let m = sign(&dofs[i]) * sign(&dofs[j]) * gm[(i, j)];
            worst.1 = worst.1.max((g[(i, j)] - m).abs() / scale);
        }
    }
    println!("reciprocity {:.1e}, mirror symmetry {:.1e}", worst.0, worst.1);
    assert!(worst.0 < 1e-14 && worst.1 < 1e-14);
}

/// The elastic flexibility carries no rigid-body motion: ∫ρA G(x, ξ) dx = 0 and
/// ∫ρA (x − L/2) G(x, ξ) dx = 0 for force and moment loads anywhere (quadrature, piecewise
/// polynomial integrand split at ξ: exact to rounding).
#[test]
fn flexibility_is_mass_orthogonal_to_rigid_modes() {
    let beam = spring();
    let l = beam.length();
    let mut worst = 0.0f64;
    for xi in [0.0, 0.21 * l, 0.5 * l, 0.9 * l, l] {
        for load in [Dof::deflection(xi), Dof::slope(xi)] {
            let mut pts = composite_rule(0.0, xi, 3, 6);
            pts.extend(composite_rule(xi, l, 3, 6));
            let outs: Vec<Dof> = pts.iter().map(|&(x, _)| Dof::deflection(x)).collect();
            let g = beam.flexibility(&outs, &[load]).unwrap();
            let (mut m0, mut m1, mut scale) = (0.0, 0.0, 0.0);
            for (k, &(x, w)) in pts.iter().enumerate() {
                m0 += w * g[(k, 0)];
                m1 += w * (x - 0.5 * l) * g[(k, 0)];
                scale += w * g[(k, 0)].abs();
            }
            worst = worst.max(m0.abs() / scale).max(m1.abs() / (scale * l));
        }
    }
    println!("rigid-body content of G: {worst:.1e} (relative to ∫|G|)");
    assert!(worst < 1e-13);
}

/// Σ_{n ≤ N} φ_n(o) φ_n(f)/k_n at the given dofs, from the (separately verified) mode shapes.
fn series(beam: &FreeFreeBeam, outputs: &[Dof], loads: &[Dof], first: usize, last: usize) -> Vec<Vec<f64>> {
    let mut s = vec![vec![0.0; loads.len()]; outputs.len()];
    for n in first..=last {
        let mode = beam.flexible_mode(n).unwrap();
        let k = beam.modal_stiffness(Mode::Flexible(n)).unwrap();
        let phi = |d: &Dof| {
            let v = mode.values(d.position).unwrap();
            if d.kind == DofKind::Slope { v.slope } else { v.shape }
        };
        let po: Vec<f64> = outputs.iter().map(phi).collect();
        let pl: Vec<f64> = loads.iter().map(phi).collect();
        for i in 0..outputs.len() {
            for j in 0..loads.len() {
                s[i][j] += po[i] * pl[j] / k;
            }
        }
    }
    s
}

/// The modal series summed to N = 4000 modes converges to the closed form, with the error
/// falling like N⁻³ (deflection/force), N⁻² (slope/force) and N⁻¹ (slope/moment) at one end,
/// where |Y_n| = 2 and |Y_n'| ≈ 2β_n, i.e. terms ~λ_n⁻⁴, λ_n⁻³, λ_n⁻². Between the two ends
/// Y_n(L) = 2(−1)ⁿ⁺¹ alternates, the tail of an alternating series is about half its next
/// term, and each order is one higher. Orders are read over N = 500 → 1000 (at N = 4000 the
/// fastest errors reach the rounding floor of the partial sums).
#[test]
fn modal_series_converges_to_closed_form() {
    let beam = spring();
    let l = beam.length();
    let ends = Dof::end_dofs(l);
    let g = beam.flexibility(&ends, &ends).unwrap();
    let checkpoints = [250usize, 500, 1000, 2000, 4000];
    let mut partial = vec![vec![0.0; 4]; 4];
    let mut errors: Vec<[[f64; 4]; 4]> = Vec::new();
    let mut done = 0;
    for &n in &checkpoints {
        let s = series(&beam, &ends, &ends, done + 1, n);
        for i in 0..4 {
            for j in 0..4 {
                partial[i][j] += s[i][j];
            }
        }
        done = n;
        errors.push(std::array::from_fn(|i| std::array::from_fn(|j| g[(i, j)] - partial[i][j])));
    }
    for (i, j, name, order) in [
        (0, 0, "w(0)/F(0)", 3.0),
        (2, 0, "w(L)/F(0)", 4.0),
        (1, 0, "θ(0)/F(0)", 2.0),
        (3, 0, "θ(L)/F(0)", 3.0),
        (1, 1, "θ(0)/M(0)", 1.0),
        (3, 1, "θ(L)/M(0)", 2.0),
    ] {
        let e: Vec<f64> = errors.iter().map(|m| m[i][j]).collect();
        let rel_1000 = (e[2] / g[(i, j)]).abs();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).abs().log2()).collect();
        println!(
            "{name}: G = {:.6e}, error at N = 250 … 4000: {} ; observed orders {}",
            g[(i, j)],
            e.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>().join(" "),
            orders.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(" ")
        );
        assert!((orders[1] - order).abs() < 0.02, "{name}: order {} vs {order}", orders[1]);
        assert!(rel_1000 < (1000.0f64).powf(1.0 - order), "{name}: {rel_1000:e}");
    }
}

/// Interior points: the diagonal terms Y_n(x)² ≈ (cos u − sin u)² and Y_n'(x)² do not
/// decay, so the deflection and slope diagonals converge like N⁻³ and N⁻¹; off the diagonal
/// the oscillating terms converge faster. Measured against the closed form at N = 4000.
#[test]
fn modal_series_converges_at_interior_points() {
    let beam = spring();
    let l = beam.length();
    let dofs = [Dof::deflection(0.3 * l), Dof::slope(0.3 * l), Dof::deflection(0.71 * l)];
    let g = beam.flexibility(&dofs, &dofs).unwrap();
    let s1 = series(&beam, &dofs, &dofs, 1, 1000);
    let s2 = series(&beam, &dofs, &dofs, 1001, 4000);
    for (i, j, name, order) in
        [(0, 0, "w(.3L)/F(.3L)", 3.0), (1, 1, "θ(.3L)/M(.3L)", 1.0), (2, 0, "w(.71L)/F(.3L)", 4.0)]
    {
        let e1 = g[(i, j)] - s1[i][j];
        let e2 = g[(i, j)] - s1[i][j] - s2[i][j];
        let observed = (e1 / e2).abs().log(4.0);
        println!("{name}: G = {:.6e}, error N = 1000: {e1:.2e}, N = 4000: {e2:.2e}, order {observed:.2}", g[(i, j)]);
        assert!(observed > order - 0.25, "{name}: order {observed}");
        assert!(e2.abs() < (4000.0f64).powf(-order + 0.5) * g[(i, i)].abs().max(g[(j, j)].abs()));
    }
}

/// The test's Hurwitz zeta against known values (it is the independent tail below).
#[test]
fn hurwitz_zeta_helper() {
    let cases = [
        (2, 1.0, PI * PI / 6.0),
        (3, 1.0, 1.202_056_903_159_594_3),
        (4, 1.0, PI.powi(4) / 90.0),
        (2, 0.5, PI * PI / 2.0),
        (4, 0.5, PI.powi(4) / 6.0),
    ];
    for (s, q, exact) in cases {
        let got = hurwitz_zeta(s, q);
        assert!(((got - exact) / exact).abs() < 1e-15, "zeta({s}, {q}) = {got}");
    }
}

/// Exact tail Σ_{n>N} c_n of the end-point series, dimensionless (L = EI = 1), for the terms
/// 4 σ_n^a p_n^b / λ_n^k (p_n = (−1)ⁿ⁺¹): terms up to mode 40 from the mpmath roots, beyond
/// that λ_n = (n+½)π and σ_n = 1 to far below rounding, summed by the Hurwitz zeta function.
fn end_tail(retained: usize, k: i32, sigma_power: i32, alternating: bool, roots: &[(usize, f64)]) -> f64 {
    let explicit_to = 40usize;
    let mut sum = 0.0;
    for &(n, lam) in roots.iter().filter(|(n, _)| *n > retained && *n <= explicit_to) {
        let sigma = (lam.cosh() - lam.cos()) / (lam.sinh() - lam.sin());
        let p = if alternating && n.is_multiple_of(2) { -1.0 } else { 1.0 };
        sum += 4.0 * p * sigma.powi(sigma_power) / lam.powi(k);
    }
    let m = retained.max(explicit_to); // the zeta part covers n > m
    let q = m as f64 + 1.5; // (n + ½) at n = m + 1
    let zeta_part = if alternating {
        // Σ_{j≥0} (−1)^{m+2+j} (q + j)^{−k} = (−1)^m 2^{−k} [ζ(k, q/2) − ζ(k, (q+1)/2)]
        let sign = if m.is_multiple_of(2) { 1.0 } else { -1.0 };
        sign * 2f64.powi(-k) * (hurwitz_zeta(k, q / 2.0) - hurwitz_zeta(k, (q + 1.0) / 2.0))
    } else {
        hurwitz_zeta(k, q)
    };
    sum + 4.0 * zeta_part / PI.powi(k)
}

/// Residual end flexibility for N retained modes equals the exact series tail Σ_{n>N}: with
/// Y_n(0) = 2, Y_n'(0) = −2σ_nβ_n, Y_n(L) = 2p_n, Y_n'(L) = 2p_nσ_nβ_n (textbook form at the
/// ends), each entry is a sum of 4σ^a p^b/λ⁴⁻ᵏ. N = 0 is the closed form itself against the
/// infinite series (e.g. Σ 4/λ_n⁴ = 1/105).
#[test]
fn residual_end_flexibility_equals_exact_tail() {
    let roots = reference_roots();
    let beam = spring();
    let (l, ei) = (beam.length(), beam.bending_stiffness());
    let ends = Dof::end_dofs(l);
    let g = beam.flexibility(&ends, &ends).unwrap();
    println!("N     max |R - tail|/|G|   max |R - tail|/|tail|");
    for retained in [0usize, 1, 2, 3, 5, 10, 30, 100, 1000, 10_000] {
        let r = beam.residual_flexibility(&ends, &ends, retained).unwrap();
        let t = |k, a, alt| end_tail(retained, k, a, alt, &roots);
        // (row, col, tail) in units of L^{3−a−b}/EI
        let entries = [
            (0, 0, t(4, 0, false)),
            (1, 0, -t(3, 1, false)),
            (1, 1, t(2, 2, false)),
            (2, 0, t(4, 0, true)),
            (3, 0, t(3, 1, true)),
            (3, 1, -t(2, 2, true)),
            (2, 1, -t(3, 1, true)), // w(L) under M(0): Y(L)Y'(0) = −4pσλ
            (3, 3, t(2, 2, false)),
            (2, 2, t(4, 0, false)),
        ];
        let (mut worst_g, mut worst_t) = (0.0f64, 0.0f64);
        for (i, j, tail) in entries {
            let power = 3 - (i % 2) as i32 - (j % 2) as i32;
            let unit = l.powi(power) / ei;
            let err = (r[(i, j)] / unit - tail).abs();
            worst_g = worst_g.max(err / (g[(i, j)] / unit).abs());
            worst_t = worst_t.max(err / tail.abs());
        }
        println!("{retained:<6} {worst_g:.1e}              {worst_t:.1e}");
        // rounding stays ~1e-16·|G| while the tails shrink like N⁻¹ … N⁻⁴, so the relative
        // error to the tail grows (printed); the absolute one is at rounding level
        assert!(worst_g < 2e-15, "N = {retained}: {worst_g:e}");
    }
}

/// At interior points the residual equals the series tail N+1 … M = 20 000 plus the smooth
/// remainder beyond M: for n > M the exponentials vanish at these points, Y_n² ≈ 1 − sin 2u
/// and (Y_n'/β_n)² ≈ 1 + sin 2u (u = β_n x), so the diagonal remainders are Σ_{n>M} λ_n⁻⁴ and
/// Σ_{n>M} λ_n⁻² (Hurwitz zeta), up to oscillating sums Σ a_n sin(nφ + c) with a_n = λ_n^{−k},
/// k = 4 − (slopes/moments among the pair), bounded by a_M/|sin(φ/2)| (Dirichlet): here
/// φ/2 ∈ {πs, π(s ± t)/2} gives at most 3·a_M, which with a margin sets the tolerance, plus
/// the rounding floor ~1e-14·|G| of the retained modes' shapes (|ΔY| ~ 1e-14, see beam_modes).
#[test]
fn residual_flexibility_equals_series_tail_at_interior_points() {
    let beam = spring();
    let (l, ei) = (beam.length(), beam.bending_stiffness());
    let s = 0.3;
    let dofs = [Dof::deflection(s * l), Dof::slope(s * l), Dof::deflection(0.71 * l)];
    let m = 20_000;
    let q = m as f64 + 1.5;
    let g = beam.flexibility(&dofs, &dofs).unwrap();
    for retained in [0usize, 2, 10, 50] {
        let r = beam.residual_flexibility(&dofs, &dofs, retained).unwrap();
        let mut tail = series(&beam, &dofs, &dofs, retained + 1, m);
        tail[0][0] += l.powi(3) / ei * hurwitz_zeta(4, q) / PI.powi(4);
        tail[2][2] += l.powi(3) / ei * hurwitz_zeta(4, q) / PI.powi(4);
        tail[1][1] += l / ei * hurwitz_zeta(2, q) / (PI * PI);
        let mut shown = Vec::new();
        for i in 0..3 {
            for j in 0..3 {
                let scale = (r[(i, i)] * r[(j, j)]).sqrt();
                let err = (r[(i, j)] - tail[i][j]).abs();
                let k = 4 - (i == 1) as i32 - (j == 1) as i32;
                let oscillating_bound = 4.0 * l.powi(k - 1) / ei / (PI * q).powi(k);
                let floor = 2e-14 * (g[(i, i)] * g[(j, j)]).sqrt();
                let allowed = 1e-12 * scale + floor + oscillating_bound;
                assert!(err <= allowed, "N = {retained}, ({i}, {j}): {err:e} > {allowed:e}");
                shown.push(format!("{:.1e}", err / scale));
            }
        }
        println!("N = {retained}: |R - tail| / residual diagonal, row-wise: {}", shown.join(" "));
    }
}

/// r₁ rows: rigid modes (1, 0) and (x − L/2, 1), flexible rows equal the mode values; the
/// modal model's parameters and residual agree with the separate functions.
#[test]
fn mode_matrix_and_modal_model() {
    let beam = spring();
    let l = beam.length();
    let dofs = Dof::evenly_spaced_pairs(l, 4);
    let xs: Vec<f64> = dofs.iter().step_by(2).map(|d| d.position).collect();
    assert_eq!(xs, vec![0.0, l / 3.0, 2.0 * l / 3.0, l]);
    let model = beam.modal_model(3, 0.02, &dofs).unwrap();
    assert_eq!(
        model.modes,
        vec![Mode::Translation, Mode::Rotation, Mode::Flexible(1), Mode::Flexible(2), Mode::Flexible(3)]
    );
    let r1 = &model.mode_matrix;
    assert_eq!((r1.nrows(), r1.ncols()), (5, 8));
    for (j, x) in xs.iter().enumerate() {
        assert_eq!((r1[(0, 2 * j)], r1[(0, 2 * j + 1)]), (1.0, 0.0));
        assert_eq!((r1[(1, 2 * j)], r1[(1, 2 * j + 1)]), (x - l / 2.0, 1.0));
        for n in 1..=3 {
            let v = beam.flexible_mode(n).unwrap().values(*x).unwrap();
            assert_eq!((r1[(n + 1, 2 * j)], r1[(n + 1, 2 * j + 1)]), (v.shape, v.slope));
        }
    }
    for (k, &mode) in model.modes.iter().enumerate() {
        let w = beam.natural_frequency(mode).unwrap();
        let mm = beam.modal_mass(mode).unwrap();
        assert_eq!(model.masses[k], mm);
        assert!((model.stiffnesses[k] - mm * w * w).abs() <= 1e-14 * model.stiffnesses[k]);
        assert!((model.dampings[k] - 2.0 * 0.02 * w * mm).abs() <= 1e-14 * model.dampings[k]);
    }
    // residual + retained modal compliances = closed form
    let g = beam.flexibility(&dofs, &dofs).unwrap();
    for i in 0..8 {
        for j in 0..8 {
            let modal: f64 = (2..5).map(|k| r1[(k, i)] * r1[(k, j)] / model.stiffnesses[k]).sum();
            let total = model.residual_flexibility[(i, j)] + modal;
            assert!((total - g[(i, j)]).abs() <= 1e-14 * (g[(i, i)] * g[(j, j)]).sqrt());
        }
    }
}

#[test]
fn bad_points_and_counts_are_errors() {
    let beam = spring();
    let l = beam.length();
    let ok = [Dof::deflection(0.0)];
    for x in [-1e-12, l * (1.0 + 1e-12), f64::NAN, f64::NEG_INFINITY] {
        let bad = [Dof::slope(x)];
        let e = beam.flexibility(&bad, &ok).unwrap_err();
        assert!(matches!(e, BeamError::PositionOutsideBeam { .. }), "{e}");
        assert!(beam.flexibility(&ok, &bad).is_err());
        assert!(beam.residual_flexibility(&ok, &bad, 3).is_err());
        assert!(beam.mode_matrix(&[Mode::Flexible(1)], &bad).is_err());
        assert!(beam.modal_model(2, 0.01, &bad).is_err());
    }
    assert_eq!(
        beam.residual_flexibility(&ok, &ok, MAX_MODES + 1).unwrap_err(),
        BeamError::TooManyModes { requested: MAX_MODES + 1, max: MAX_MODES }
    );
    assert!(beam.mode_matrix(&[Mode::Flexible(0)], &ok).is_err());
    assert!(matches!(beam.modal_model(2, -0.5, &ok), Err(BeamError::InvalidDampingRatio { .. })));
    // empty point sets are fine: empty matrices
    assert_eq!(beam.flexibility(&[], &ok).unwrap().nrows(), 0);
}
