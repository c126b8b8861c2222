//! Modal analysis: undamped natural frequencies and mode shapes (symmetric K, M pencil), damped eigenvalues,
//! damping ratios and complex mode shapes (quadratic eigenproblem), each with its residual.
//!
//! Frequency-dependent elements (catalogue couplings) are evaluated at each mode's own frequency: the
//! undamped ω_j solves ω = √λ_j(K(ω)), the damped pair solves ω = Im λ_j(K(ω), C(ω)), by fixed-point
//! iteration (the catalogue stiffness changes by at most 0.37·C_Tstat/ω0 per rad/s, a contraction) with the
//! iteration count reported.

use crate::assembly::Assembly;
use crate::error::ComputeError;
use crate::la::Pattern;
use crate::la::qep::Qep;
use crate::la::sym_eigen;
use faer::c64;
use rayon::prelude::*;

/// Options of a modal analysis.
#[derive(Debug, Clone)]
pub struct ModeOptions {
    /// Operating speed of the speed node (propeller damping) [rad/s].
    pub speed: f64,
    /// Number of undamped modes (rigid included) and of damped pairs; `None` = all for small models.
    pub count: Option<usize>,
    /// Largest relative residual accepted for an eigenpair [-].
    pub residual_tolerance: f64,
    /// Relative tolerance of the self-consistent frequency iteration [-].
    pub frequency_tolerance: f64,
}

impl Default for ModeOptions {
    fn default() -> Self {
        ModeOptions { speed: 0.0, count: None, residual_tolerance: 1e-10, frequency_tolerance: 1e-12 }
    }
}

/// Default number of modes: all of them for small models, 12 for large ones.
pub fn default_count(asm: &Assembly) -> usize {
    if asm.n() <= 60 { asm.n() } else { 12 }
}

/// An undamped mode.
#[derive(Debug, Clone)]
pub struct UndampedMode {
    /// Natural frequency ω [rad/s] (0 for rigid-body modes).
    pub omega: f64,
    /// Rigid-body mode.
    pub rigid: bool,
    /// Node angles, scaled so that the largest absolute angle is +1 [-].
    pub shape: Vec<f64>,
    /// DOF vector (M-normalised).
    pub vector: Vec<f64>,
    /// ‖Kx − ω²Mx‖/(‖K‖_F‖x‖) [-].
    pub residual: f64,
    /// Self-consistency iterations (0 when nothing depends on frequency).
    pub iterations: usize,
}

impl UndampedMode {
    /// Natural frequency \[Hz\].
    pub fn frequency_hz(&self) -> f64 {
        self.omega / (2.0 * std::f64::consts::PI)
    }
}

/// A damped mode (one of a complex-conjugate pair, Im λ > 0).
#[derive(Debug, Clone)]
pub struct DampedMode {
    /// Eigenvalue λ [1/s].
    pub eigenvalue: c64,
    /// Node angles, scaled so the largest is 1 (real, positive) [-].
    pub shape: Vec<c64>,
    /// ‖Q(λ)x‖/(‖K‖_F‖x‖) [-].
    pub residual: f64,
    /// Self-consistency iterations.
    pub iterations: usize,
    /// DOF vector (unit 2-norm).
    pub vector: Vec<c64>,
}

impl DampedMode {
    /// Damped natural frequency Im λ/2π \[Hz\].
    pub fn frequency_hz(&self) -> f64 {
        self.eigenvalue.im / (2.0 * std::f64::consts::PI)
    }

    /// Damping ratio ζ = −Re λ/|λ| [-].
    pub fn damping_ratio(&self) -> f64 {
        -self.eigenvalue.re / self.eigenvalue.norm()
    }
}

/// All modal results at one operating speed.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Operating speed [rad/s].
    pub speed: f64,
    /// Undamped modes, ascending, rigid first.
    pub undamped: Vec<UndampedMode>,
    /// Damped modes, ascending in frequency.
    pub damped: Vec<DampedMode>,
    /// Real eigenvalues (overdamped motions and rigid-body zeros) [1/s].
    pub real_eigenvalues: Vec<f64>,
    /// Residual tolerance that every pair met [-].
    pub residual_tolerance: f64,
}

/// Undamped and damped modes of an assembly.
pub fn modes(asm: &Assembly, opts: &ModeOptions) -> Result<Modes, ComputeError> {
    let count = opts.count.unwrap_or_else(|| default_count(asm)).min(asm.n());
    // the damped route projects onto the undamped modes: the Ritz vectors beyond `count` (as many again, up to
    // 40 more) widen its subspace at no extra solve
    let extra = if asm.n() > crate::la::qep::DENSE_LIMIT { count.clamp(4, 40) } else { 0 };
    let (undamped, extra_vectors) = undamped_with_extra(asm, count, extra, opts)?;
    let pairs = count.min(asm.n());
    let (damped, real_eigenvalues) = damped_from_basis(asm, pairs, &undamped, extra_vectors, opts)?;
    Ok(Modes { speed: opts.speed, undamped, damped, real_eigenvalues, residual_tolerance: opts.residual_tolerance })
}

/// The `count` lowest undamped modes (rigid-body modes included and flagged).
pub fn undamped_modes(asm: &Assembly, count: usize, opts: &ModeOptions) -> Result<Vec<UndampedMode>, ComputeError> {
    Ok(undamped_with_extra(asm, count, 0, opts)?.0)
}

/// [`undamped_modes`] and the DOF vectors of the next `extra` Ritz pairs (unchecked, for a trial subspace).
fn undamped_with_extra(
    asm: &Assembly,
    count: usize,
    extra: usize,
    opts: &ModeOptions,
) -> Result<(Vec<UndampedMode>, Vec<Vec<f64>>), ComputeError> {
    let pattern = &asm.pattern;
    let count = count.min(asm.n());
    let solve_with = |omega: f64, want: usize, extra: usize| {
        let (k, _) = asm.stiffness_damping(opts.speed, omega);
        let energy = |q: &[f64]| asm.strain_energy(omega, q);
        let apply = |q: &[f64]| asm.stiffness_times(omega, q);
        let elements = sym_eigen::Elementwise { energy: &energy, apply: &apply, rigid_modes: asm.rigid_modes };
        sym_eigen::lowest_with_extra(pattern, &k, asm.mass(), want, extra, Some(&elements))
    };
    let solve = |omega: f64, want: usize| -> Result<Vec<sym_eigen::SymPair>, ComputeError> {
        Ok(solve_with(omega, want, 0)?.0)
    };
    let (base, extra_vectors) = solve_with(0.0, count, extra)?;
    let mut checked = Vec::with_capacity(count);
    let flexible_scale = base.iter().skip(asm.rigid_modes).map(|p| p.value).find(|v| *v > 0.0).unwrap_or(1.0);
    // |K| for the rigid-body check, built once
    let abs_k: Vec<f64> = if asm.rigid_modes > 0 {
        asm.stiffness_damping(opts.speed, 0.0).0.iter().map(|v| v.abs()).collect()
    } else {
        Vec::new()
    };
    for (j, pair) in base.into_iter().enumerate() {
        let rigid = j < asm.rigid_modes;
        let (mut pair, mut iterations) = (pair, 0usize);
        if rigid {
            // ≈ 0 against the first flexible mode, or against what K's own rounding makes of a zero eigenvalue
            // at this vector (k_ii = Σ k_e is rounded to ε·|K|): ε|x|ᵀ|K||x|/xᵀMx, which a soft first mode in a
            // model with stiff springs can exceed
            let abs_x: Vec<f64> = pair.vector.iter().map(|v| v.abs()).collect();
            let xkx_abs: f64 = sym_eigen::matvec(pattern, &abs_k, &abs_x).iter().zip(&abs_x).map(|(a, b)| a * b).sum();
            let xmx: f64 =
                sym_eigen::matvec(pattern, asm.mass(), &pair.vector).iter().zip(&pair.vector).map(|(a, b)| a * b).sum();
            let rounding = 64.0 * f64::EPSILON * xkx_abs / xmx;
            if pair.value > (1e-8 * flexible_scale).max(rounding) {
                return Err(ComputeError::failed(
                    "undamped modes",
                    format!(
                        "expected {} rigid-body mode(s) but eigenvalue {} is ω² = {:.3e}, not ≈ 0",
                        asm.rigid_modes, j, pair.value
                    ),
                ));
            }
        } else if asm.is_frequency_dependent() {
            let mut omega = pair.value.sqrt();
            loop {
                iterations += 1;
                let p =
                    solve(omega, j + 1)?.pop().ok_or_else(|| ComputeError::failed("undamped modes", "no eigenpair"))?;
                let next = p.value.sqrt();
                pair = p;
                let change = (next - omega).abs() / next;
                omega = next;
                if change <= opts.frequency_tolerance {
                    break;
                }
                if iterations >= 100 {
                    return Err(ComputeError::NoConvergence {
                        context: format!("self-consistent frequency of undamped mode {}", j + 1),
                        iterations,
                        reached: change,
                        wanted: opts.frequency_tolerance,
                    });
                }
            }
        }
        if pair.residual.is_nan() || pair.residual > opts.residual_tolerance {
            return Err(ComputeError::EigenResidual {
                context: "undamped modes".into(),
                index: j + 1,
                re: pair.value,
                im: 0.0,
                residual: pair.residual,
                tolerance: opts.residual_tolerance,
            });
        }
        checked.push((pair, rigid, iterations));
    }
    // the mode shapes, each on its own (any thread count gives the same bits)
    let out = checked
        .into_par_iter()
        .map(|(pair, rigid, iterations)| UndampedMode {
            omega: if rigid { 0.0 } else { pair.value.sqrt() },
            rigid,
            shape: unit_shape(asm.node_angles(&pair.vector)),
            vector: pair.vector,
            residual: pair.residual,
            iterations,
        })
        .collect();
    Ok((out, extra_vectors))
}

/// Node angles scaled so that the largest absolute angle is +1.
fn unit_shape(mut angles: Vec<f64>) -> Vec<f64> {
    let big = angles.iter().copied().fold(0.0f64, |m, a| if a.abs() > m.abs() { a } else { m });
    angles.iter_mut().for_each(|a| *a = if big != 0.0 { *a / big } else { 0.0 });
    angles
}

/// Fixed point ω = Im λ(ω) by polishing one pair with the couplings re-evaluated at each ω; `None` when it
/// does not settle within 50 iterations (the caller then falls back to full solves).
pub(crate) fn self_consistent_polish(
    asm: &Assembly,
    opts: &ModeOptions,
    lu: &mut crate::la::ZSolver,
    start: crate::la::qep::QepPair,
) -> Result<Option<(crate::la::qep::QepPair, usize)>, ComputeError> {
    let mut pair = start;
    for it in 1..=50 {
        let omega = pair.value.im;
        if omega <= 0.0 {
            return Ok(None);
        }
        let (k, c) = asm.stiffness_damping(opts.speed, omega);
        let qep = Qep { pattern: &asm.pattern, k: &k, c: &c, m: asm.mass() };
        let next = qep.polish(lu, pair.value, pair.vector.clone())?;
        let done = (next.value.im - omega).abs() <= opts.frequency_tolerance * next.value.im.abs();
        pair = next;
        if done {
            // the residual at the final ω, with the couplings evaluated there
            let (k, c) = asm.stiffness_damping(opts.speed, pair.value.im);
            let qep = Qep { pattern: &asm.pattern, k: &k, c: &c, m: asm.mass() };
            pair.residual = qep.residual(pair.value, &pair.vector);
            return Ok(Some((pair, it)));
        }
    }
    Ok(None)
}

/// Continue one damped pair to another operating speed by polishing it there (couplings re-evaluated at its
/// own frequency when they depend on it). `None` when the polish does not settle.
pub(crate) fn continue_pair(
    asm: &Assembly,
    speed: f64,
    lu: &mut crate::la::ZSolver,
    start: crate::la::qep::QepPair,
) -> Result<Option<crate::la::qep::QepPair>, ComputeError> {
    let opts = ModeOptions { speed, ..ModeOptions::default() };
    if asm.is_frequency_dependent() {
        return Ok(self_consistent_polish(asm, &opts, lu, start)?.map(|(p, _)| p));
    }
    let (k, c) = asm.stiffness_damping(speed, start.value.im);
    let qep = Qep { pattern: &asm.pattern, k: &k, c: &c, m: asm.mass() };
    let p = qep.polish(lu, start.value, start.vector)?;
    Ok((p.residual <= opts.residual_tolerance).then_some(p))
}

/// The preconditioner's factorisation shared by the threads: a Cholesky factor is read-only in its solves; the
/// LU fallback (K + τM not positive definite) keeps a workspace and solves one right-hand side at a time.
enum Shared {
    Cholesky(faer::sparse::linalg::solvers::Llt<usize, f64>, usize),
    Lu(std::sync::Mutex<Box<crate::la::SparseLuReal>>),
}

impl Shared {
    fn new(solver: sym_eigen::ShiftedSolver) -> Self {
        match solver {
            sym_eigen::ShiftedSolver::Cholesky(llt, n) => Shared::Cholesky(llt, n),
            sym_eigen::ShiftedSolver::Lu(lu) => Shared::Lu(std::sync::Mutex::new(lu)),
        }
    }

    /// b ← P⁻¹b.
    fn solve_in_place(&self, b: &mut [f64]) -> Result<(), ComputeError> {
        match self {
            Shared::Cholesky(llt, n) => {
                use faer::prelude::Solve;
                llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(b, *n, 1));
                if b.iter().all(|v| v.is_finite()) {
                    Ok(())
                } else {
                    Err(ComputeError::Singular {
                        context: "damped modes: sparse Cholesky solve of K + τM".into(),
                        detail: "the solution is not finite".into(),
                    })
                }
            }
            Shared::Lu(lu) => lu.lock().unwrap_or_else(std::sync::PoisonError::into_inner).solve_in_place(b),
        }
    }
}

/// Shift for the damped problem: below the first flexible mode, in the left half-plane.
///
/// When `undamped` holds only rigid-body modes (`--count 1`) the first flexible mode is computed here: a fixed
/// σ = −1 rad/s would set the scale that tells the rigid-body double zero (split by ~√ε into ±real values)
/// from real eigenvalues wrongly for models whose frequencies are far from 1 rad/s.
fn damped_shift(asm: &Assembly, undamped: &[UndampedMode], opts: &ModeOptions) -> Result<f64, ComputeError> {
    if let Some(m) = undamped.iter().find(|m| !m.rigid && m.omega > 0.0) {
        return Ok(-0.25 * m.omega);
    }
    if asm.n() > asm.rigid_modes {
        let more = undamped_modes(asm, asm.rigid_modes + 1, opts)?;
        if let Some(m) = more.iter().find(|m| !m.rigid && m.omega > 0.0) {
            return Ok(-0.25 * m.omega);
        }
    }
    Ok(-1.0)
}

/// The `pairs` lowest damped pairs and the real eigenvalues.
///
/// Large models (n > [`crate::la::qep::DENSE_LIMIT`]) project the quadratic problem onto the undamped modes
/// ([`Qep::nearest_from`]); the Arnoldi route remains the fallback.
pub fn damped_modes(
    asm: &Assembly,
    pairs: usize,
    undamped: &[UndampedMode],
    opts: &ModeOptions,
) -> Result<(Vec<DampedMode>, Vec<f64>), ComputeError> {
    damped_from_basis(asm, pairs, undamped, Vec::new(), opts)
}

/// [`damped_modes`] with `extra` trial vectors beside the undamped modes' (the next Ritz vectors). They are
/// dropped after the first solve unless the couplings depend on frequency (then every re-evaluation solves
/// again): at 10⁶ DOFs they are 8 MB each.
fn damped_from_basis(
    asm: &Assembly,
    pairs: usize,
    undamped: &[UndampedMode],
    extra: Vec<Vec<f64>>,
    opts: &ModeOptions,
) -> Result<(Vec<DampedMode>, Vec<f64>), ComputeError> {
    let sigma = damped_shift(asm, undamped, opts)?;
    let pattern: &Pattern = &asm.pattern;
    let mut extra = Some(extra);
    // one symmetric positive definite factorisation K + τM, τ = σ², preconditions every expansion of every
    // pair at every frequency (the stiffness at the first flexible mode suffices for a preconditioner)
    let projected = asm.n() > crate::la::qep::DENSE_LIMIT && undamped.iter().any(|u| !u.rigid);
    let precondition = if projected {
        let first = undamped.iter().find(|m| !m.rigid).map_or(0.0, |m| m.omega);
        let (k, _) = asm.stiffness_damping(opts.speed, first);
        Some(Shared::new(sym_eigen::ShiftedSolver::new(pattern, &k, asm.mass(), sigma * sigma)?.1))
    } else {
        None
    };
    let solve = |omega: f64, want: usize, extra: &[Vec<f64>]| {
        let (k, c) = asm.stiffness_damping(opts.speed, omega);
        let qep = Qep { pattern, k: &k, c: &c, m: asm.mass() };
        let start: Vec<&[f64]> = undamped.iter().map(|u| &u.vector[..]).chain(extra.iter().map(|v| &v[..])).collect();
        match &precondition {
            Some(p) => qep.nearest_from(sigma, want, &start, &|z| p.solve_in_place(z)),
            None => qep.nearest(sigma, want),
        }
    };
    let split = |all: Vec<crate::la::qep::QepPair>| {
        let mut complex: Vec<_> = all.iter().filter(|p| p.value.im > 0.0).cloned().collect();
        complex.sort_by(|a, b| a.value.im.total_cmp(&b.value.im));
        let mut real: Vec<_> = all.into_iter().filter(|p| p.value.im == 0.0).collect();
        real.sort_by(|a, b| b.value.re.total_cmp(&a.value.re));
        (complex, real)
    };
    let first_flexible = undamped.iter().find(|m| !m.rigid).map_or(0.0, |m| m.omega);
    let (base_complex, base_real) = split(solve(first_flexible, pairs, extra.as_deref().unwrap_or(&[]))?);
    if !asm.is_frequency_dependent() {
        extra = None;
    }
    let extra = extra.unwrap_or_default();
    let mut out = Vec::new();
    let check = |p: &crate::la::qep::QepPair, index: usize| -> Result<(), ComputeError> {
        if p.residual.is_nan() || p.residual > opts.residual_tolerance {
            return Err(ComputeError::EigenResidual {
                context: "damped modes".into(),
                index,
                re: p.value.re,
                im: p.value.im,
                residual: p.residual,
                tolerance: opts.residual_tolerance,
            });
        }
        Ok(())
    };
    // the complex LU (its symbolic analysis is O(n)) only when the couplings depend on frequency
    let mut lu = None;
    for (j, pair) in base_complex.into_iter().take(pairs).enumerate() {
        let (mut pair, mut iterations) = (pair, 0usize);
        if asm.is_frequency_dependent() {
            // Fast path: re-evaluate the couplings at ω = Im λ and polish the same pair (nonlinear inverse
            // iteration), then verify against a full solve at the final ω.
            let lu = match &mut lu {
                Some(lu) => lu,
                None => lu.insert(crate::la::ZSolver::new(pattern)?),
            };
            let fast = self_consistent_polish(asm, opts, lu, pair.clone())?;
            let verified = match &fast {
                Some((p, _)) => {
                    let (cx, _) = split(solve(p.value.im, j + 1, &extra)?);
                    cx.get(j).is_some_and(|q| (q.value - p.value).norm() <= 1e-9 * p.value.norm())
                }
                None => false,
            };
            if let (true, Some((p, it))) = (verified, fast) {
                pair = p;
                iterations = it;
            } else {
                let mut omega = pair.value.im;
                loop {
                    iterations += 1;
                    let (cx, _) = split(solve(omega, j + 1, &extra)?);
                    let p = cx.into_iter().nth(j).ok_or_else(|| {
                        ComputeError::failed(
                            format!("damped mode {}", j + 1),
                            format!("the pair disappeared when the couplings were evaluated at ω = {omega:.6e} rad/s (overdamped there)"),
                        )
                    })?;
                    let next = p.value.im;
                    pair = p;
                    let done = (next - omega).abs() <= opts.frequency_tolerance * next;
                    omega = next;
                    if done {
                        break;
                    }
                    if iterations >= 100 {
                        return Err(ComputeError::NoConvergence {
                            context: format!("self-consistent frequency of damped mode {}", j + 1),
                            iterations,
                            reached: f64::NAN,
                            wanted: opts.frequency_tolerance,
                        });
                    }
                }
            }
        }
        check(&pair, j + 1)?;
        let angles = asm.node_angles(&pair.vector);
        let big = angles.iter().copied().fold(c64::new(0.0, 0.0), |m, a| if a.norm() > m.norm() { a } else { m });
        let shape = angles.iter().map(|a| if big.norm() > 0.0 { a / big } else { c64::new(0.0, 0.0) }).collect();
        out.push(DampedMode {
            eigenvalue: pair.value,
            shape,
            residual: pair.residual,
            iterations,
            vector: pair.vector,
        });
    }
    for (i, p) in base_real.iter().enumerate() {
        check(p, out.len() + i + 1)?;
    }
    let real = base_real.iter().map(|p| p.value.re).collect();
    Ok((out, real))
}
