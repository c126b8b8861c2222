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

use crate::element::Element;
use crate::error::InputError;
use crate::la::{LANES, Lane, Pattern};
use crate::model::{ElementKind, End, Model};
use faer::c64;
use std::sync::Arc;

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

pub use crate::element::Combination;

/// The placed elements' local maps, flat: element e's local coordinates are `locals[e]..locals[e + 1]`, and
/// local coordinate a is Σ coefficient·q[DOF] over `terms[ptr[a]..ptr[a + 1]]`. One array instead of one
/// allocation per combination, so the element-wise products (xᵀKx, K·x) walk memory in order: on a 100 000
/// element chain they took 80 ns per element chasing the nested vectors.
#[derive(Debug, Clone, Default)]
struct LocalMaps {
    locals: Vec<usize>,
    ptr: Vec<usize>,
    terms: Vec<(usize, f64)>,
}

impl LocalMaps {
    fn new() -> Self {
        LocalMaps { locals: vec![0], ptr: vec![0], terms: Vec::new() }
    }

    /// Append the next element's map.
    fn push(&mut self, map: &[Combination]) {
        for c in map {
            self.terms.extend_from_slice(c);
            self.ptr.push(self.terms.len());
        }
        self.locals.push(self.ptr.len() - 1);
    }

    /// The local coordinates u of element `e` for the DOF vector `q`, into `u` (cleared first).
    fn gather(&self, e: usize, q: &[f64], u: &mut Vec<f64>) {
        u.clear();
        for a in self.locals[e]..self.locals[e + 1] {
            u.push(self.terms[self.ptr[a]..self.ptr[a + 1]].iter().map(|&(d, f)| q[d] * f).sum::<f64>());
        }
    }

    /// out += Aᵀf: the local forces `f` of element `e` on the DOFs.
    fn scatter_add(&self, e: usize, f: &[f64], out: &mut [f64]) {
        for (a, fa) in (self.locals[e]..self.locals[e + 1]).zip(f) {
            for &(d, c) in &self.terms[self.ptr[a]..self.ptr[a + 1]] {
                out[d] += fa * c;
            }
        }
    }
}

/// A frequency-dependent element's contribution: stamp(ω)[a][b]·coefficient at each pattern position.
#[derive(Debug, Clone)]
struct Dependent {
    element: Arc<dyn Element>,
    /// (position in the pattern, local row a, local column b, coefficient c_a·c_b).
    entries: Vec<(usize, usize, usize, f64)>,
}

/// The pattern entries of an element with local map `map`: (position, local row a, local column b, c_a·c_b).
fn stamp_entries(pattern: &Pattern, map: &[crate::element::Combination]) -> Vec<(usize, usize, usize, f64)> {
    let mut entries = Vec::new();
    for (a, ca) in map.iter().enumerate() {
        for (b, cb) in map.iter().enumerate() {
            for &(i, ci) in ca {
                for &(j, cj) in cb {
                    entries.push((pattern.position(i, j).expect("entry in pattern"), a, b, ci * cj));
                }
            }
        }
    }
    entries
}

/// The assembled linear system of a model.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// The model it came from (shared, not copied: at 10⁶ DOFs a model is 330 MB).
    pub model: Arc<Model>,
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
    /// The elements whose stamp depends on the operating speed (the propeller law), evaluated at each speed.
    speed_dependents: Vec<Dependent>,
    /// Named outputs (node angles, element torques).
    pub outputs: Vec<Output>,
    /// Number of rigid-body modes (0 when some element is grounded, else 1).
    pub rigid_modes: usize,
    /// The elements, in model order, and their local maps.
    elements: Vec<Arc<dyn Element>>,
    maps: LocalMaps,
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
    /// Assemble a model (a copy of it is kept).
    pub fn new(model: &Model) -> Assembly {
        Assembly::shared(Arc::new(model.clone()))
    }

    /// Assemble a model that the caller shares with the assembly (no copy).
    pub fn shared(model: Arc<Model>) -> Assembly {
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
        let mut elements = Vec::new();
        let mut maps = LocalMaps::new();
        for (i, node) in model.nodes.iter().enumerate() {
            outputs.push(Output {
                name: node.name.clone(),
                kind: OutputKind::NodeAngle,
                terms: vec![node_dof[i]],
                law: TorqueLaw::Direct,
                alias: false,
            });
            outputs.push(Output {
                name: format!("{}.speed", node.name),
                kind: OutputKind::NodeSpeed,
                terms: vec![node_dof[i]],
                law: TorqueLaw::Rate,
                alias: false,
            });
        }
        // every element alike: its stamp scattered through its local map (or kept for evaluation at ω), its outputs
        for (ei, (e, map)) in model.elements.iter().zip(local_maps).enumerate() {
            let element = e.kind.element();
            if element.is_frequency_dependent() {
                dependents.push(Dependent { element: element.clone(), entries: stamp_entries(&pattern, &map) });
            } else {
                let stamp = element.stamp(0.0);
                scatter(&pattern, &mut k, &map, &stamp.stiffness);
                scatter(&pattern, &mut m, &map, &stamp.mass);
                scatter(&pattern, &mut c, &map, &stamp.damping);
            }
            outputs.extend(element.outputs(&e.name, ei, &map));
            maps.push(&map);
            elements.push(element);
        }
        // the propeller law: a damper to ground on its node whose linearisation depends on the operating speed
        let speed_dependents: Vec<Dependent> = model
            .propeller
            .iter()
            .map(|p| {
                let element: Arc<dyn Element> = Arc::new(p.law(model.speed_ratios[p.node]));
                Dependent { element, entries: stamp_entries(&pattern, &[vec![node_dof[p.node]]]) }
            })
            .collect();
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
            speed_dependents,
            outputs,
            rigid_modes,
            elements,
            maps,
        }
    }

    /// Lowest frequency at which the dynamic stiffness K − ω²M + iωC of this train is solved [rad/s]: 0 for a
    /// grounded train, else 1e-6·max_i √(K_ii/M_ii).
    ///
    /// A free train's K is singular (its rigid-body mode), so at ω = 0 the solve has no meaning, and just above
    /// it the condition number grows as (ω_max/ω)²: at this floor it is about 1e12, which still leaves four
    /// significant digits of a double. Frequencies below it are excluded by the commands (with a note) and
    /// refused by [`crate::linear::transfer()`] and [`crate::linear::forced_response`].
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
        self.speed_dependents.iter().any(|d| d.element.is_speed_dependent())
    }

    /// Stiffness and damping values at operating speed `speed` (speed node, [rad/s]) with frequency-dependent
    /// elements evaluated at `omega` [rad/s] (C_Tdyn(ω), and κ·C_Tdyn/ω as viscous damping).
    pub fn stiffness_damping(&self, speed: f64, omega: f64) -> (Vec<f64>, Vec<f64>) {
        let mut k = self.k.clone();
        let mut c = self.c.clone();
        for dep in &self.dependents {
            let stamp = dep.element.stamp(omega);
            for &(p, a, b, f) in &dep.entries {
                k[p] += stamp.stiffness[a][b] * f;
                c[p] += stamp.damping[a][b] * f;
            }
        }
        self.add_speed_dependents(speed, omega, &mut k, &mut c);
        (k, c)
    }

    /// Adds the speed-dependent stamps at `speed` and `omega` [rad/s] to the stiffness and damping values.
    fn add_speed_dependents(&self, speed: f64, omega: f64, k: &mut [f64], c: &mut [f64]) {
        for dep in &self.speed_dependents {
            let stamp = dep.element.stamp_at_speed(omega, speed);
            for &(p, a, b, f) in &dep.entries {
                k[p] += stamp.stiffness[a][b] * f;
                c[p] += stamp.damping[a][b] * f;
            }
        }
    }

    /// Linearised propeller damping at speed-node speed `speed` [N·m·s/rad].
    pub fn propeller_damping(&self, speed: f64) -> f64 {
        self.speed_dependents.first().map_or(0.0, |d| d.element.stamp_at_speed(0.0, speed).damping[0][0])
    }

    /// The speed-independent part of the values, for building a dynamic stiffness quickly.
    pub fn dynamic_stiffness_base(&self, speed: f64) -> DynamicStiffness {
        let (mut k, mut c) = (self.k.clone(), self.c.clone());
        // the speed-dependent stamps (the propeller law's damping) do not depend on ω
        self.add_speed_dependents(speed, 0.0, &mut k, &mut c);
        DynamicStiffness { k, c, m: self.m.clone(), dependents: self.dependents.clone() }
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
        let mut u = Vec::new();
        let mut e = 0.0;
        for (i, element) in self.elements.iter().enumerate() {
            self.maps.gather(i, q, &mut u);
            e += element.strain_energy(omega, &u);
        }
        e
    }

    /// K(ω)·q, the gradient of [`Self::strain_energy`], summed element by element from twists [N·m].
    ///
    /// Why not the assembled K: its diagonal k_ii = Σ k_e is rounded to ε·max k_e, which for a soft spring
    /// next to a stiff one is a large relative change of the soft spring. An eigenpair's residual built from
    /// element forces keeps every element's own relative accuracy, so refining against it recovers the low
    /// modes that the assembled matrix only gives to a few digits when the stiffnesses span many decades.
    pub fn stiffness_times(&self, omega: f64, q: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        let (mut u, mut f) = (Vec::new(), Vec::new());
        for (i, element) in self.elements.iter().enumerate() {
            self.maps.gather(i, q, &mut u);
            f.clear();
            f.resize(u.len(), 0.0);
            element.elastic_forces(omega, &u, &mut f);
            self.maps.scatter_add(i, &f, &mut out);
        }
        out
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
        self.dependent_entries(omega, |p, z| out[p] += z);
    }

    /// [`DynamicStiffness::fill`] at [`LANES`] frequencies `omega` [rad/s] into the lanes of `out` (length nnz):
    /// each lane the same bits as `fill` at its frequency.
    pub fn fill_lanes(&self, omega: &[f64; LANES], out: &mut [Lane]) {
        let w2: [f64; LANES] = std::array::from_fn(|l| omega[l] * omega[l]);
        for (p, o) in out.iter_mut().enumerate() {
            for l in 0..LANES {
                o.re[l] = self.k[p] - w2[l] * self.m[p];
                o.im[l] = omega[l] * self.c[p];
            }
        }
        for (l, &w) in omega.iter().enumerate() {
            self.dependent_entries(w, |p, z| {
                out[p].re[l] += z.re;
                out[p].im[l] += z.im;
            });
        }
    }

    /// The frequency-dependent elements' terms of Z(ω), entry by entry: `add(position, value)`.
    fn dependent_entries(&self, omega: f64, mut add: impl FnMut(usize, c64)) {
        for dep in &self.dependents {
            // a lumped frequency-dependent element gives its complex stiffness; otherwise K + iωC − ω²M of its stamp
            let z = dep.element.complex_stiffness(omega);
            let stamp = if z.is_none() { Some(dep.element.stamp(omega)) } else { None };
            for &(p, a, b, f) in &dep.entries {
                let zab = match (&z, &stamp) {
                    (Some(z), _) => *z,
                    (None, Some(s)) => {
                        c64::new(s.stiffness[a][b] - omega * omega * s.mass[a][b], omega * s.damping[a][b])
                    }
                    (None, None) => unreachable!("one of the two is set"),
                };
                add(p, zab * f);
            }
        }
    }
}

/// Number of node DOFs (they come first).
fn n_nodes_dofs(dofs: &[Dof]) -> usize {
    dofs.iter().filter(|d| matches!(d, Dof::Node { .. })).count()
}

/// Merge duplicate DOFs in a combination.
pub(crate) fn merge(mut c: Combination) -> Combination {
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
