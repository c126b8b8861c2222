//! Assembly: a validated [`Model`] → sparse M, C, K on one pattern, plus the frequency- and speed-dependent
//! contributions, named inputs and outputs, and the first-order descriptor form.
//!
//! Degrees of freedom (DOFs):
//! - one angle per *gear group* (nodes joined by rigid gears move together: θ_i = s_i·q, with s_i the node's
//!   speed ratio to the group's first node), which reduces a geared train consistently to independent
//!   coordinates (kinetic energy ½Σ J_i s_i² q̇², strain energy of an element ½k(s_a q_a − s_b q_b)²);
//! - the modal coordinates η_0 … η_N of every distributed shaft (see [`crate::shaft`]).
//!
//! The equations are M·q̈ + C·q̇ + K·q = B·u. Catalogue couplings contribute the complex stiffness
//! C_Tdyn(ω)(1 + iκ(ω)) in the frequency domain (or C_Tdyn(ω) and κC_Tdyn/ω at a chosen ω for modes); the
//! propeller contributes its linearised damping dQ/dω = 2k|Ω| at the operating speed Ω.

mod outputs;

pub use outputs::{Output, OutputKind, TorqueLaw};

use crate::coupling::CatalogueCoupling;
use crate::error::InputError;
use crate::la::Pattern;
use crate::model::{ElementKind, End, Model};
use faer::c64;

/// What a DOF is.
#[derive(Debug, Clone, PartialEq)]
pub enum Dof {
    /// The angle of a gear group, measured at its first node \[rad\].
    Node {
        /// Index in [`Model::nodes`] of the group's first node (the smallest index among the nodes joined by
        /// gears); the DOF is that node's angle.
        node: usize,
    },
    /// Modal coordinate `mode` of distributed shaft `element` \[rad\].
    ShaftMode {
        /// Index in [`Model::elements`] of the distributed shaft.
        element: usize,
        /// Number of the free-free mode cos(nπx/L): 0 for the rigid-body mode, 1 … N for the retained flexible
        /// modes.
        mode: usize,
    },
}

/// A linear combination Σ coeff·q_dof.
pub type Combination = Vec<(usize, f64)>;

/// A frequency-dependent element contribution: law(ω) · (aᵀq)·a.
#[derive(Debug, Clone)]
struct Dependent {
    law: CatalogueCoupling,
    /// (position in the pattern, coefficient a_p·a_q).
    entries: Vec<(usize, f64)>,
}

/// One element's strain energy, kept apart so it can be summed without cancellation.
#[derive(Debug, Clone)]
enum EnergyTerm {
    /// ½k·φ², φ = combination.
    Twist { twist: Combination, stiffness: f64 },
    /// ½C_Tdyn(ω)·φ².
    Catalogue { twist: Combination, law: CatalogueCoupling },
    /// ½dᵀK_r d with d = θ_ends − Φη (residual compliance of a distributed shaft).
    Residual { d: [Combination; 2], kr: [[f64; 2]; 2] },
    /// ½k_n η_n².
    Modal { dof: usize, stiffness: f64 },
}

/// The assembled linear system of a model.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// The model it came from.
    pub model: Model,
    /// DOF descriptions.
    pub dofs: Vec<Dof>,
    /// θ_node = scale·q[dof], per node.
    node_dof: Vec<(usize, f64)>,
    /// Shared sparsity pattern of M, C, K and the dynamic stiffness.
    pub pattern: Pattern,
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    dependents: Vec<Dependent>,
    /// Propeller damping: position of the diagonal entry and s_p².
    propeller: Option<(usize, f64)>,
    /// Named outputs (node angles, element torques).
    pub outputs: Vec<Output>,
    /// Number of rigid-body modes (0 when some element is grounded, else 1).
    pub rigid_modes: usize,
    energy: Vec<EnergyTerm>,
}

/// The first-order descriptor form E·ż = A·z + B·u, z = [q; q̇].
pub struct Descriptor {
    /// E = diag(I, M).
    pub e: faer::sparse::SparseColMat<usize, f64>,
    /// A = [[0, I], [−K, −C]].
    pub a: faer::sparse::SparseColMat<usize, f64>,
    /// B (2n × inputs).
    pub b: faer::Mat<f64>,
}

impl Assembly {
    /// Assemble a model.
    pub fn new(model: &Model) -> Assembly {
        let n_nodes = model.nodes.len();
        // gear groups: union-find, root = smallest node index
        let mut parent: Vec<usize> = (0..n_nodes).collect();
        fn find(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        for g in &model.gears {
            let (a, b) = (find(&mut parent, g.from), find(&mut parent, g.to));
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            parent[hi] = lo;
        }
        let mut dofs = Vec::new();
        let mut group_dof = vec![usize::MAX; n_nodes];
        let mut node_dof = vec![(0usize, 0.0f64); n_nodes];
        for i in 0..n_nodes {
            let r = find(&mut parent, i);
            if group_dof[r] == usize::MAX {
                group_dof[r] = dofs.len();
                dofs.push(Dof::Node { node: r });
            }
            node_dof[i] = (group_dof[r], model.speed_ratios[i] / model.speed_ratios[r]);
        }
        for (ei, e) in model.elements.iter().enumerate() {
            if let ElementKind::DistributedShaft(s) = &e.kind {
                for mode in 0..=s.modes {
                    dofs.push(Dof::ShaftMode { element: ei, mode });
                }
            }
        }
        let n = dofs.len();

        // local → global maps per element, and the collected (i, j) entries
        let end_comb = |end: End| -> Combination {
            match end {
                End::Node(i) => vec![node_dof[i]],
                End::Ground => Vec::new(),
            }
        };
        let mut entries: Vec<(usize, usize)> = Vec::new();
        let mut local_maps: Vec<Vec<Combination>> = Vec::new();
        let mut next_modal = n_nodes_dofs(&dofs);
        for e in &model.elements {
            let mut map = vec![end_comb(e.from), end_comb(e.to)];
            if let ElementKind::DistributedShaft(s) = &e.kind {
                for _ in 0..=s.modes {
                    map.push(vec![(next_modal, 1.0)]);
                    next_modal += 1;
                }
            } else {
                // lumped: one local coordinate, the twist
                let mut twist = map[0].clone();
                twist.extend(map[1].iter().map(|&(d, c)| (d, -c)));
                map = vec![merge(twist)];
            }
            for a in &map {
                for b in &map {
                    for &(i, _) in a {
                        for &(j, _) in b {
                            entries.push((i, j));
                        }
                    }
                }
            }
            local_maps.push(map);
        }
        let pattern = Pattern::new(n, entries);
        let nnz = pattern.nnz();
        let (mut m, mut c, mut k) = (vec![0.0; nnz], vec![0.0; nnz], vec![0.0; nnz]);
        let diag = |d: usize| pattern.position(d, d).expect("diagonal is in the pattern");

        for (i, node) in model.nodes.iter().enumerate() {
            let (d, s) = node_dof[i];
            m[diag(d)] += node.inertia * s * s;
            c[diag(d)] += node.damping * s * s;
        }

        let mut dependents = Vec::new();
        let mut outputs = Vec::new();
        let mut energy = Vec::new();
        for (i, node) in model.nodes.iter().enumerate() {
            outputs.push(Output {
                name: node.name.clone(),
                kind: OutputKind::NodeAngle,
                terms: vec![node_dof[i]],
                law: TorqueLaw::Direct,
            });
            outputs.push(Output {
                name: format!("{}.speed", node.name),
                kind: OutputKind::NodeSpeed,
                terms: vec![node_dof[i]],
                law: TorqueLaw::Rate,
            });
        }
        for (ei, e) in model.elements.iter().enumerate() {
            let map = &local_maps[ei];
            match &e.kind {
                ElementKind::Shaft { stiffness, damping } | ElementKind::LinearCoupling { stiffness, damping } => {
                    scatter(&pattern, &mut k, map, &[vec![*stiffness]]);
                    scatter(&pattern, &mut c, map, &[vec![*damping]]);
                    energy.push(EnergyTerm::Twist { twist: map[0].clone(), stiffness: *stiffness });
                    outputs.push(Output {
                        name: e.name.clone(),
                        kind: OutputKind::ElementTorque { element: ei },
                        terms: map[0].clone(),
                        law: TorqueLaw::Spring { stiffness: *stiffness, damping: *damping },
                    });
                }
                ElementKind::CatalogueCoupling(cat) => {
                    let mut dep = Dependent { law: cat.clone(), entries: Vec::new() };
                    for &(i, ci) in &map[0] {
                        for &(j, cj) in &map[0] {
                            let p = pattern.position(i, j).expect("entry in pattern");
                            dep.entries.push((p, ci * cj));
                        }
                    }
                    dependents.push(dep);
                    energy.push(EnergyTerm::Catalogue { twist: map[0].clone(), law: cat.clone() });
                    outputs.push(Output {
                        name: e.name.clone(),
                        kind: OutputKind::ElementTorque { element: ei },
                        terms: map[0].clone(),
                        law: TorqueLaw::Catalogue(cat.clone()),
                    });
                }
                ElementKind::DistributedShaft(s) => {
                    let (kl, ml, cl) = distributed_local(s);
                    let r = s.residual_end_flexibility(s.modes);
                    let det = r[0][0] * r[1][1] - r[0][1] * r[1][0];
                    let kr = [[r[1][1] / det, -r[0][1] / det], [-r[1][0] / det, r[0][0] / det]];
                    let mut d = [map[0].clone(), map[1].clone()];
                    for (end, dd) in d.iter_mut().enumerate() {
                        for mode in 0..=s.modes {
                            let phi = crate::shaft::UniformShaft::end_shape(mode)[end];
                            for &(dof, cf) in &map[2 + mode] {
                                dd.push((dof, -phi * cf));
                            }
                        }
                    }
                    energy.push(EnergyTerm::Residual { d, kr });
                    for mode in 1..=s.modes {
                        energy.push(EnergyTerm::Modal { dof: map[2 + mode][0].0, stiffness: s.modal_stiffness(mode) });
                    }
                    scatter(&pattern, &mut k, map, &kl);
                    scatter(&pattern, &mut m, map, &ml);
                    scatter(&pattern, &mut c, map, &cl);
                    // end torques: T_from = row 0 of K_loc·u, torque delivered at `to` = −row 1
                    for (row, sign, suffix) in [(0usize, 1.0, "from"), (1, -1.0, "to")] {
                        let mut terms = Vec::new();
                        for (col, comb) in map.iter().enumerate() {
                            for &(d, cf) in comb {
                                terms.push((d, sign * kl[row][col] * cf));
                            }
                        }
                        let terms = merge(terms);
                        let kind = OutputKind::ShaftEndTorque { element: ei, to_end: row == 1 };
                        if row == 0 {
                            outputs.push(Output {
                                name: e.name.clone(),
                                kind: kind.clone(),
                                terms: terms.clone(),
                                law: TorqueLaw::Direct,
                            });
                        }
                        outputs.push(Output {
                            name: format!("{}.{suffix}", e.name),
                            kind,
                            terms,
                            law: TorqueLaw::Direct,
                        });
                    }
                }
            }
        }
        let propeller = model.propeller.as_ref().map(|p| {
            let (d, s) = node_dof[p.node];
            (diag(d), s * s)
        });
        let rigid_modes =
            if model.elements.iter().any(|e| e.from == End::Ground || e.to == End::Ground) { 0 } else { 1 };
        Assembly {
            model: model.clone(),
            dofs,
            node_dof,
            pattern,
            m,
            c,
            k,
            dependents,
            propeller,
            outputs,
            rigid_modes,
            energy,
        }
    }

    /// Lowest frequency at which the dynamic stiffness K − ω²M + iωC of this train is solved [rad/s]: 0 for a
    /// grounded train, else 1e-6·max_i √(K_ii/M_ii).
    ///
    /// A free train's K is singular (its rigid-body mode), so at ω = 0 the solve has no meaning, and just above
    /// it the condition number grows as (ω_max/ω)²: at this floor it is about 1e12, which still leaves four
    /// significant digits of a double. Frequencies below it are excluded by the commands (with a note) and
    /// refused by [`crate::linear::transfer`] and [`crate::linear::forced_response`].
    pub fn singular_frequency_floor(&self) -> f64 {
        if self.rigid_modes == 0 {
            return 0.0;
        }
        let (k, _) = self.stiffness_damping(0.0, 0.0);
        let top = (0..self.n())
            .filter_map(|i| self.pattern.position(i, i).map(|p| k[p] / self.m[p]))
            .filter(|r| r.is_finite())
            .fold(0.0, f64::max);
        1e-6 * top.sqrt()
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Mass matrix values on the pattern [kg·m²].
    pub fn mass(&self) -> &[f64] {
        &self.m
    }

    /// θ_node = scale·q_dof.
    pub fn node_dof(&self, node: usize) -> (usize, f64) {
        self.node_dof[node]
    }

    /// True when some element depends on frequency.
    pub fn is_frequency_dependent(&self) -> bool {
        !self.dependents.is_empty()
    }

    /// True when something depends on the operating speed (the propeller law).
    pub fn is_speed_dependent(&self) -> bool {
        self.propeller.is_some_and(|_| self.model.propeller.as_ref().is_some_and(|p| p.law_coefficient > 0.0))
    }

    /// Stiffness and damping values at operating speed `speed` (speed node, [rad/s]) with frequency-dependent
    /// elements evaluated at `omega` [rad/s] (C_Tdyn(ω), and κ·C_Tdyn/ω as viscous damping).
    pub fn stiffness_damping(&self, speed: f64, omega: f64) -> (Vec<f64>, Vec<f64>) {
        let mut k = self.k.clone();
        let mut c = self.c.clone();
        for dep in &self.dependents {
            let kd = dep.law.dynamic_stiffness(omega);
            let cd = if omega.abs() > 0.0 { dep.law.damping_coefficient(omega) } else { 0.0 };
            for &(p, a) in &dep.entries {
                k[p] += kd * a;
                c[p] += cd * a;
            }
        }
        if let Some((p, s2)) = self.propeller {
            c[p] += self.propeller_damping(speed) * s2;
        }
        (k, c)
    }

    /// Linearised propeller damping at speed-node speed `speed` [N·m·s/rad].
    pub fn propeller_damping(&self, speed: f64) -> f64 {
        match (&self.model.propeller, self.model.propeller.as_ref().map(|p| self.model.speed_ratios[p.node])) {
            (Some(p), Some(r)) => p.damping(speed * r),
            _ => 0.0,
        }
    }

    /// The speed-independent part of the values, for building a dynamic stiffness quickly.
    pub fn dynamic_stiffness_base(&self, speed: f64) -> DynamicStiffness {
        let mut c = self.c.clone();
        if let Some((p, s2)) = self.propeller {
            c[p] += self.propeller_damping(speed) * s2;
        }
        DynamicStiffness { k: self.k.clone(), c, m: self.m.clone(), dependents: self.dependents.clone() }
    }

    /// Force vector of a unit torque at a node.
    pub fn unit_torque(&self, node: usize) -> Vec<f64> {
        let mut b = vec![0.0; self.n()];
        let (d, s) = self.node_dof[node];
        b[d] += s;
        b
    }

    /// Find a named output (a node angle, an element torque, `shaft.from` / `shaft.to`).
    pub fn output(&self, name: &str) -> Option<&Output> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// Find a named output or give an argument error listing what exists.
    pub fn output_or_error(&self, argument: &str, name: &str) -> Result<&Output, InputError> {
        self.output(name).ok_or_else(|| {
            let known: Vec<&str> = self.outputs.iter().map(|o| o.name.as_str()).collect();
            InputError::argument(argument, format!("`{name}` is not a node or element (known: {})", known.join(", ")))
        })
    }

    /// Physical node angles from a DOF vector.
    pub fn node_angles<T: Copy + std::ops::Mul<f64, Output = T>>(&self, q: &[T]) -> Vec<T> {
        self.node_dof.iter().map(|&(d, s)| q[d] * s).collect()
    }

    /// Strain energy ½qᵀK(ω)q of a real DOF vector, summed element by element from twists (no cancellation
    /// between large stiffness terms), with frequency-dependent elements at `omega` \[J\].
    pub fn strain_energy(&self, omega: f64, q: &[f64]) -> f64 {
        let comb = |c: &Combination| c.iter().map(|&(d, f)| q[d] * f).sum::<f64>();
        let mut e = 0.0;
        for t in &self.energy {
            e += match t {
                EnergyTerm::Twist { twist, stiffness } => 0.5 * stiffness * comb(twist).powi(2),
                EnergyTerm::Catalogue { twist, law } => 0.5 * law.dynamic_stiffness(omega) * comb(twist).powi(2),
                EnergyTerm::Residual { d, kr } => {
                    let (a, b) = (comb(&d[0]), comb(&d[1]));
                    0.5 * (kr[0][0] * a * a + 2.0 * kr[0][1] * a * b + kr[1][1] * b * b)
                }
                EnergyTerm::Modal { dof, stiffness } => 0.5 * stiffness * q[*dof] * q[*dof],
            };
        }
        e
    }

    /// First-order descriptor form at operating speed `speed` with frequency-dependent elements at `omega`,
    /// with one input column per node in `inputs` (unit torque).
    pub fn descriptor(&self, speed: f64, omega: f64, inputs: &[usize]) -> Descriptor {
        use faer::sparse::{SparseColMat, Triplet};
        let n = self.n();
        let (k, c) = self.stiffness_damping(speed, omega);
        let (cp, ri) = (self.pattern.col_ptr(), self.pattern.row_idx());
        let mut te = Vec::new();
        let mut ta = Vec::new();
        for i in 0..n {
            te.push(Triplet::new(i, i, 1.0));
            ta.push(Triplet::new(i, n + i, 1.0));
        }
        for j in 0..n {
            for p in cp[j]..cp[j + 1] {
                let i = ri[p];
                if self.m[p] != 0.0 {
                    te.push(Triplet::new(n + i, n + j, self.m[p]));
                }
                if k[p] != 0.0 {
                    ta.push(Triplet::new(n + i, j, -k[p]));
                }
                if c[p] != 0.0 {
                    ta.push(Triplet::new(n + i, n + j, -c[p]));
                }
            }
        }
        let e = SparseColMat::try_new_from_triplets(2 * n, 2 * n, &te).expect("valid triplets");
        let a = SparseColMat::try_new_from_triplets(2 * n, 2 * n, &ta).expect("valid triplets");
        let mut b = faer::Mat::<f64>::zeros(2 * n, inputs.len());
        for (col, &node) in inputs.iter().enumerate() {
            let (d, s) = self.node_dof[node];
            b[(n + d, col)] += s;
        }
        Descriptor { e, a, b }
    }
}

/// Values of Z(ω) = K + iωC − ω²M + Σ k*_e(ω)·a_e a_eᵀ on the pattern, with the speed fixed.
#[derive(Debug, Clone)]
pub struct DynamicStiffness {
    k: Vec<f64>,
    c: Vec<f64>,
    m: Vec<f64>,
    dependents: Vec<Dependent>,
}

impl DynamicStiffness {
    /// Write Z(ω) into `out` (length nnz).
    pub fn fill(&self, omega: f64, out: &mut [c64]) {
        let w2 = omega * omega;
        for (p, o) in out.iter_mut().enumerate() {
            *o = c64::new(self.k[p] - w2 * self.m[p], omega * self.c[p]);
        }
        for dep in &self.dependents {
            let z = dep.law.complex_stiffness(omega);
            for &(p, a) in &dep.entries {
                out[p] += z * a;
            }
        }
    }
}

/// Number of node DOFs (they come first).
fn n_nodes_dofs(dofs: &[Dof]) -> usize {
    dofs.iter().filter(|d| matches!(d, Dof::Node { .. })).count()
}

/// Merge duplicate DOFs in a combination.
fn merge(mut c: Combination) -> Combination {
    c.sort_by_key(|&(d, _)| d);
    let mut out: Combination = Vec::new();
    for (d, v) in c {
        match out.last_mut() {
            Some((ld, lv)) if *ld == d => *lv += v,
            _ => out.push((d, v)),
        }
    }
    out
}

/// values += Lᵀ·local·L with L given by `map` (local coordinate → combination of DOFs).
fn scatter(pattern: &Pattern, values: &mut [f64], map: &[Combination], local: &[Vec<f64>]) {
    for (a, ca) in map.iter().enumerate() {
        for (b, cb) in map.iter().enumerate() {
            let v = local[a][b];
            if v == 0.0 {
                continue;
            }
            for &(i, fi) in ca {
                for &(j, fj) in cb {
                    let p = pattern.position(i, j).expect("entry in pattern");
                    values[p] += v * fi * fj;
                }
            }
        }
    }
}

/// A small dense element matrix, row-major.
type LocalMatrix = Vec<Vec<f64>>;

/// Local stiffness, mass and damping of a distributed shaft over u = [θ_from, θ_to, η_0 … η_N]:
/// K = [[K_r, −K_r Φ], [−Φᵀ K_r, Φᵀ K_r Φ + diag(k_n)]], M = diag(0, 0, m_n), C = diag(0, 0, c_n),
/// with K_r the inverse of the exact residual end flexibility and Φ the 2 × (N+1) end mode shapes.
fn distributed_local(s: &crate::shaft::UniformShaft) -> (LocalMatrix, LocalMatrix, LocalMatrix) {
    let nm = s.modes + 1;
    let dim = 2 + nm;
    let r = s.residual_end_flexibility(s.modes);
    let det = r[0][0] * r[1][1] - r[0][1] * r[1][0];
    let kr = [[r[1][1] / det, -r[0][1] / det], [-r[1][0] / det, r[0][0] / det]];
    let phi: Vec<[f64; 2]> = (0..nm).map(crate::shaft::UniformShaft::end_shape).collect();
    let mut k = vec![vec![0.0; dim]; dim];
    let mut m = vec![vec![0.0; dim]; dim];
    let mut c = vec![vec![0.0; dim]; dim];
    for a in 0..2 {
        for b in 0..2 {
            k[a][b] = kr[a][b];
        }
        for n in 0..nm {
            // (K_r Φ)[a][n]
            let krphi = kr[a][0] * phi[n][0] + kr[a][1] * phi[n][1];
            k[a][2 + n] = -krphi;
            k[2 + n][a] = -krphi;
        }
    }
    for p in 0..nm {
        for q in 0..nm {
            let mut v = 0.0;
            for a in 0..2 {
                for b in 0..2 {
                    v += phi[p][a] * kr[a][b] * phi[q][b];
                }
            }
            k[2 + p][2 + q] = v;
        }
        k[2 + p][2 + p] += s.modal_stiffness(p);
        m[2 + p][2 + p] = s.modal_inertia(p);
        c[2 + p][2 + p] = s.modal_damping(p);
    }
    (k, m, c)
}
