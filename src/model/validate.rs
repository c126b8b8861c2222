//! TOML text → validated [`Model`], with one-line errors that name the file and the key.

use super::file::*;
use super::*;
use crate::coupling::CatalogueCoupling;
use crate::input::{MAGNITUDE_RANGE, structure_error, syntax_error};
use crate::propeller::PropellerGeometry;
use serde::Deserialize;

mod cylinders;

/// Parse and validate.
pub(super) fn parse(text: &str, source: &str) -> Result<Model, InputError> {
    validate(read(text, source)?, source)
}

/// Parse, before validation (the text can be dropped after it: the sections own their strings).
pub(super) fn read(text: &str, source: &str) -> Result<ModelFile, InputError> {
    if text.lines().all(|l| l.trim().is_empty() || l.trim_start().starts_with('#')) {
        return Err(InputError::key(
            source,
            "name",
            "missing: the file is empty or only comments (a model needs `name` and at least one [[inertia]])",
        ));
    }
    let raw = match read_in_pieces(text) {
        Some(raw) => raw,
        None if text.len() as u64 > crate::input::read::MAX_MODEL_FILE_BYTES => {
            use crate::input::read::{MAX_MODEL_FILE_BYTES, MAX_MODEL_FILE_IN_PIECES_BYTES, mib};
            return Err(InputError::Read {
                file: source.to_string(),
                reason: format!(
                    "the file is {}, above the limit of {} for a model file read as one document; a larger one \
                     (up to {}) is read a few hundred [[inertia]] and [[shaft]] tables at a time, and this one \
                     cannot be: it has a syntax or key error, or its tables are written in another form",
                    mib(text.len() as u64),
                    mib(MAX_MODEL_FILE_BYTES),
                    mib(MAX_MODEL_FILE_IN_PIECES_BYTES)
                ),
            });
        }
        None => {
            let de = toml::Deserializer::parse(text).map_err(|e| syntax_error(text, source, &e))?;
            serde_path_to_error::deserialize(de).map_err(|e| structure_error(text, source, e))?
        }
    };
    Ok(raw)
}

/// The `[[inertia]]` and `[[shaft]]` tables a few hundred at a time, in the order written.
#[derive(Deserialize)]
struct InertiaPiece {
    #[serde(deserialize_with = "crate::input::strict::tables")]
    inertia: Vec<InertiaEntry>,
}

#[derive(Deserialize)]
struct ShaftPiece {
    #[serde(deserialize_with = "crate::input::strict::tables")]
    shaft: Vec<ShaftEntry>,
}

/// The model file read in pieces ([`crate::input::sections`]): runs of up to 512 `[[inertia]]` or `[[shaft]]`
/// tables one run at a time, then the rest of the file as one document, with no key-path tracking. The whole
/// file's document tree (about 5 kB per inertia–shaft pair) is never built, and only the success path runs
/// here: `None` when any piece is not a valid document on its own, or when the rest names `inertia` or `shaft`
/// itself (e.g. `[inertia.x]`, where the pieces would not read as the whole), and the caller then reads the
/// whole file the usual way, so that every error and message is the whole file's. No piece, nor the rest, is
/// read above [`crate::input::read::MAX_MODEL_FILE_BYTES`], the bound on what is read as one document.
fn read_in_pieces(text: &str) -> Option<ModelFile> {
    let whole = crate::input::read::MAX_MODEL_FILE_BYTES as usize;
    const BULK: [&str; 2] = ["inertia", "shaft"];
    const RUN: usize = 512;
    let sections = crate::input::sections::sections(text, &BULK);
    let count = |k: usize| sections.iter().filter(|s| s.bulk == Some(k)).count();
    let (mut inertia, mut shaft) = (Vec::with_capacity(count(0)), Vec::with_capacity(count(1)));
    // the text between runs: each stretch must be a document on its own (so that the run after it starts at the
    // top level), and together they are the rest
    let mut stretches = Vec::new();
    let mut i = 0;
    while let Some(s) = sections.get(i) {
        let same = |t: &&crate::input::sections::Section| t.bulk == s.bulk;
        let run = sections[i..].iter().take(if s.bulk.is_some() { RUN } else { usize::MAX }).take_while(same).count();
        let piece = &text[s.start..sections[i + run - 1].end];
        if piece.len() > whole {
            return None;
        }
        match s.bulk {
            None => stretches.push(piece),
            Some(0) => inertia.extend(InertiaPiece::deserialize(toml::Deserializer::parse(piece).ok()?).ok()?.inertia),
            Some(_) => shaft.extend(ShaftPiece::deserialize(toml::Deserializer::parse(piece).ok()?).ok()?.shaft),
        }
        i += run;
    }
    if stretches.len() > 1 && !stretches.iter().all(|s| toml::de::DeTable::parse(s).is_ok()) {
        return None;
    }
    let rest = stretches.concat();
    if rest.len() > whole {
        return None;
    }
    let rest = toml::de::DeTable::parse(&rest).ok()?;
    if BULK.iter().any(|k| rest.get_ref().contains_key(*k)) {
        return None;
    }
    let mut raw = ModelFile::deserialize(toml::Deserializer::from(rest)).ok()?;
    (raw.inertia, raw.shaft) = (inertia, shaft);
    Some(raw)
}

/// Validate the sections of a model, however they were written (a parsed file or [`super::ModelBuilder`]).
pub(super) fn validate(raw: ModelFile, source: &str) -> Result<Model, InputError> {
    Validator { file: source, index: Default::default() }.model(raw)
}

struct Validator<'a> {
    file: &'a str,
    /// Node name → index, filled once the nodes are read (lookups are O(1) for big models).
    index: std::cell::RefCell<std::collections::HashMap<String, usize>>,
}

type R<T> = Result<T, InputError>;

impl Validator<'_> {
    fn err(&self, key: impl Into<String>, message: impl Into<String>) -> InputError {
        InputError::key(self.file, key, message)
    }

    /// `check(key)` with the key formatted only when the check fails: it runs under an empty key first and, on
    /// failure, again under `key()` for its message (the checks are pure), so the many elements of a big model
    /// pay no formatting for keys that no message names.
    fn keyed<T>(&self, key: impl FnOnce() -> String, check: impl Fn(&str) -> R<T>) -> R<T> {
        check("").or_else(|_| check(&key()))
    }

    fn finite(&self, key: &str, v: f64) -> R<f64> {
        if !v.is_finite() {
            return Err(self.err(key, format!("must be a finite number, got {v}")));
        }
        if v.abs() > MAGNITUDE_RANGE.1 {
            return Err(self.err(
                key,
                format!(
                    "{} is beyond ±{:e}: no drive-train quantity in SI units is that large, and the analyses' \
                     products of it would overflow",
                    crate::error::short(v),
                    MAGNITUDE_RANGE.1
                ),
            ));
        }
        Ok(v)
    }

    fn positive(&self, key: &str, v: f64) -> R<f64> {
        self.finite(key, v)?;
        if v <= 0.0 {
            return Err(self.err(key, format!("must be > 0, got {v}")));
        }
        if v < MAGNITUDE_RANGE.0 {
            return Err(self.err(
                key,
                format!(
                    "{} is below {:e}: no drive-train quantity in SI units is that small, and the analyses divide \
                     by it",
                    crate::error::short(v),
                    MAGNITUDE_RANGE.0
                ),
            ));
        }
        Ok(v)
    }

    /// An element's optional `maximum_torque` (finite, > 0) under the key base `base`, e.g. `shaft[1]` [N·m].
    fn maximum_torque(&self, base: &str, v: Option<f64>) -> R<Option<f64>> {
        v.map(|x| self.positive(&format!("{base}.maximum_torque"), x)).transpose()
    }

    fn non_negative(&self, key: &str, v: f64) -> R<f64> {
        self.finite(key, v)?;
        if v >= 0.0 { Ok(v) } else { Err(self.err(key, format!("must be ≥ 0, got {v}"))) }
    }

    fn name(&self, key: &str, s: &str) -> R<String> {
        let t = s.trim();
        if t.is_empty() {
            return Err(self.err(key, "must not be empty"));
        }
        if t == GROUND {
            return Err(self.err(key, format!("`{GROUND}` is reserved for the fixed reference")));
        }
        if t.parse::<f64>().is_ok_and(|x| !x.is_finite()) {
            // a name shown in a table must never read as a non-finite number (the output check looks for them)
            return Err(self.err(key, format!("`{t}` reads as a non-finite number; choose another name")));
        }
        Ok(t.to_string())
    }

    fn end(&self, key: &str, name: &str, nodes: &[Node]) -> R<End> {
        if name == GROUND {
            return Ok(End::Ground);
        }
        self.index.borrow().get(name).copied().map(End::Node).ok_or_else(|| {
            let mut known: Vec<&str> = nodes.iter().take(12).map(|n| n.name.as_str()).collect();
            if nodes.len() > 12 {
                known.push("…");
            }
            self.err(key, format!("names unknown node `{name}` (nodes: {}, or `{GROUND}`)", known.join(", ")))
        })
    }

    fn node(&self, key: &str, name: &str, nodes: &[Node]) -> R<usize> {
        match self.end(key, name, nodes)? {
            End::Node(i) => Ok(i),
            End::Ground => Err(self.err(key, format!("must name a rotating node, not `{GROUND}`"))),
        }
    }

    fn ends(&self, base: &str, from: &str, to: &str, nodes: &[Node]) -> R<(End, End)> {
        let f = self.keyed(|| format!("{base}.from"), |k| self.end(k, from, nodes))?;
        let t = self.keyed(|| format!("{base}.to"), |k| self.end(k, to, nodes))?;
        if f == t {
            return Err(self.err(format!("{base}.to"), format!("the element joins `{from}` to itself")));
        }
        Ok((f, t))
    }

    fn model(&self, raw: ModelFile) -> R<Model> {
        if raw.name.trim().is_empty() {
            return Err(self.err("name", "must not be empty"));
        }
        if raw.inertia.is_empty() {
            return Err(self.err("inertia", "missing: a model needs at least one [[inertia]]"));
        }
        let mut nodes: Vec<Node> = Vec::with_capacity(raw.inertia.len());
        self.index.borrow_mut().reserve(raw.inertia.len());
        for (i, e) in raw.inertia.iter().enumerate() {
            let at = |field: &str| format!("inertia[{i}].{field}");
            let name = self.keyed(|| at("name"), |k| self.name(k, &e.name))?;
            match self.index.borrow_mut().entry(name.clone()) {
                std::collections::hash_map::Entry::Occupied(_) => {
                    return Err(self.err(at("name"), format!("duplicate node name `{name}`")));
                }
                std::collections::hash_map::Entry::Vacant(v) => v.insert(nodes.len()),
            };
            let inertia = self.keyed(|| at("inertia"), |k| self.positive(k, e.inertia))?;
            let damping = self.keyed(|| at("damping"), |k| self.non_negative(k, e.damping))?;
            nodes.push(Node { name, inertia, damping });
        }

        // the engine by cylinder: one node per throw, after the file's inertias
        let throws = match &raw.cylinders {
            Some(c) => Some(self.cylinder_physics(c)?),
            None => None,
        };
        let mut throw_nodes = Vec::new();
        let mut connection = 0;
        if let (Some(c), Some(t)) = (&raw.cylinders, &throws) {
            connection = self.node("cylinders.connect_to", &c.connect_to, &nodes)?;
            let j = cylinders::throw_inertia(t);
            for (i, name) in t.names.iter().enumerate() {
                if self.index.borrow().contains_key(name) {
                    return Err(self.err(
                        format!("cylinders.throw_names[{i}]"),
                        format!("duplicate node name `{name}` (throw {} of [cylinders])", i + 1),
                    ));
                }
                self.index.borrow_mut().insert(name.clone(), nodes.len());
                throw_nodes.push(nodes.len());
                nodes.push(Node { name: name.clone(), inertia: j, damping: c.throw_damping });
            }
        }

        // the names of the elements and gears so far (the nodes' are the index's); the key is formatted only for
        // the message
        let mut names = std::collections::HashSet::with_capacity(raw.shaft.len());
        let mut unique = |key: &dyn Fn() -> String, name: &str| -> R<()> {
            if self.index.borrow().contains_key(name) || !names.insert(name.to_string()) {
                return Err(self.err(key(), format!("name `{name}` is already used by another node or element")));
            }
            Ok(())
        };

        let mut elements = Vec::with_capacity(raw.shaft.len());
        if let Some(c) = &raw.cylinders {
            for e in self.crank_elements(c, &throw_nodes, connection, &nodes) {
                unique(&|| "cylinders".into(), &e.name)?;
                elements.push(e);
            }
        }
        // (element index, (table, index) of the key base, stress keys, lumped): filled in once the rated speed is
        // known
        let mut sections = Vec::new();
        for (i, e) in raw.shaft.iter().enumerate() {
            let base = || format!("shaft[{i}]");
            let at = |field: &str| format!("shaft[{i}].{field}");
            let name = self.keyed(|| at("name"), |k| self.name(k, &e.name))?;
            unique(&|| at("name"), &name)?;
            let (from, to) = self.keyed(base, |b| self.ends(b, &e.from, &e.to, &nodes))?;
            let stiffness = self.keyed(|| at("stiffness"), |k| self.positive(k, e.stiffness))?;
            let damping = self.keyed(|| at("damping"), |k| self.non_negative(k, e.damping))?;
            let maximum_torque = self.keyed(base, |b| self.maximum_torque(b, e.maximum_torque))?;
            let keys = e.section_keys();
            if keys != SectionKeys::default() {
                // without any stress key a lumped shaft has no stress check (as shaft_stress would find)
                sections.push((elements.len(), ("shaft", i), keys, true));
            }
            elements.push(Element {
                name,
                from,
                to,
                kind: ElementKind::Shaft { stiffness, damping },
                stress: None,
                limits: None,
                maximum_torque,
                damper: false,
            });
        }
        for (i, e) in raw.distributed_shaft.iter().enumerate() {
            let base = format!("distributed_shaft[{i}]");
            let name = self.name(&format!("{base}.name"), &e.name)?;
            unique(&|| format!("{base}.name"), &name)?;
            let (from, to) = self.ends(&base, &e.from, &e.to, &nodes)?;
            let length = self.positive(&format!("{base}.length"), e.length)?;
            let outer = self.positive(&format!("{base}.outer_diameter"), e.outer_diameter)?;
            let inner = self.non_negative(&format!("{base}.inner_diameter"), e.inner_diameter)?;
            if inner >= outer {
                return Err(self.err(
                    format!("{base}.inner_diameter"),
                    format!("must be smaller than outer_diameter = {outer}, got {inner}"),
                ));
            }
            let g = self.positive(&format!("{base}.shear_modulus"), e.shear_modulus)?;
            let rho = self.positive(&format!("{base}.density"), e.density)?;
            if e.modes > 200 {
                return Err(self.err(format!("{base}.modes"), format!("must be ≤ 200, got {}", e.modes)));
            }
            let zeta = self.non_negative(&format!("{base}.damping_ratio"), e.damping_ratio)?;
            let shaft = UniformShaft {
                length,
                outer_diameter: outer,
                inner_diameter: inner,
                shear_modulus: g,
                density: rho,
                modes: e.modes,
                damping_ratio: zeta,
            };
            let maximum_torque = self.maximum_torque(&base, e.maximum_torque)?;
            sections.push((elements.len(), ("distributed_shaft", i), e.section_keys(), false));
            elements.push(Element {
                name,
                from,
                to,
                kind: ElementKind::DistributedShaft(shaft),
                stress: None,
                limits: None,
                maximum_torque,
                damper: false,
            });
        }
        for (i, c) in raw.coupling.iter().enumerate() {
            let base = format!("coupling[{i}]");
            match c {
                CouplingEntry::Linear { name, from, to, stiffness, damping, maximum_torque, damper } => {
                    let name = self.name(&format!("{base}.name"), name)?;
                    unique(&|| format!("{base}.name"), &name)?;
                    let (from, to) = self.ends(&base, from, to, &nodes)?;
                    let stiffness = self.positive(&format!("{base}.stiffness"), *stiffness)?;
                    let damping = self.non_negative(&format!("{base}.damping"), *damping)?;
                    let maximum_torque = self.maximum_torque(&base, *maximum_torque)?;
                    if *damper && damping == 0.0 {
                        return Err(self.err(
                            format!("{base}.damper"),
                            "a damper needs its `damping` > 0 (its failure is that damping removed)",
                        ));
                    }
                    elements.push(Element {
                        name,
                        from,
                        to,
                        kind: ElementKind::LinearCoupling { stiffness, damping },
                        stress: None,
                        limits: None,
                        maximum_torque,
                        damper: *damper,
                    });
                }
                CouplingEntry::Catalogue {
                    name,
                    from,
                    to,
                    static_stiffness,
                    characteristic_frequency,
                    nominal_torque,
                    inner_inertia,
                    outer_inertia,
                    physical_model,
                    cells,
                    physical_coupling,
                    permissible_vibratory_torque,
                    permissible_power_loss,
                    maximum_torque,
                } => {
                    let name = self.name(&format!("{base}.name"), name)?;
                    unique(&|| format!("{base}.name"), &name)?;
                    let (f, t) = self.ends(&base, from, to, &nodes)?;
                    let cat = CatalogueCoupling {
                        static_stiffness: self.positive(&format!("{base}.static_stiffness"), *static_stiffness)?,
                        characteristic_frequency: self
                            .positive(&format!("{base}.characteristic_frequency"), *characteristic_frequency)?,
                        nominal_torque: self.positive(&format!("{base}.nominal_torque"), *nominal_torque)?,
                        inner_inertia: self.non_negative(&format!("{base}.inner_inertia"), *inner_inertia)?,
                        outer_inertia: self.non_negative(&format!("{base}.outer_inertia"), *outer_inertia)?,
                    };
                    // The members are bolted to their nodes: their inertia moves with them.
                    if let End::Node(k) = f {
                        nodes[k].inertia += cat.inner_inertia;
                    }
                    if let End::Node(k) = t {
                        nodes[k].inertia += cat.outer_inertia;
                    }
                    let key = format!("{base}.physical_model");
                    let hc = match (physical_model, physical_coupling) {
                        (Some(_), Some(_)) => {
                            return Err(
                                self.err(key, "give a physical_model file or a physical coupling in code, not both")
                            );
                        }
                        (Some(path), None) => Some(self.physical_model(&key, path)?),
                        (None, Some(hc)) => Some((**hc).clone()),
                        (None, None) => None,
                    };
                    let physical = match hc {
                        Some(hc) => Some(Box::new(self.physical_fit(&key, hc, *cells, &cat)?)),
                        None if cells.is_some() => {
                            return Err(self.err(format!("{base}.cells"), "is only used with physical_model"));
                        }
                        None => None,
                    };
                    let opt = |key: &str, v: &Option<f64>| -> R<Option<f64>> {
                        v.map(|x| self.positive(&format!("{base}.{key}"), x)).transpose()
                    };
                    let limits = CouplingLimits {
                        nominal_torque: cat.nominal_torque,
                        permissible_vibratory_torque: opt(
                            "permissible_vibratory_torque",
                            permissible_vibratory_torque,
                        )?,
                        permissible_power_loss: opt("permissible_power_loss", permissible_power_loss)?,
                    };
                    let kind = ElementKind::CatalogueCoupling(CouplingRecord { catalogue: cat, physical });
                    let maximum_torque = self.maximum_torque(&base, *maximum_torque)?;
                    elements.push(Element {
                        name,
                        from: f,
                        to: t,
                        kind,
                        stress: None,
                        limits: Some(limits),
                        maximum_torque,
                        damper: false,
                    });
                }
            }
        }

        let mut gears = Vec::new();
        for (i, g) in raw.gear.iter().enumerate() {
            let base = format!("gear[{i}]");
            let name = self.name(&format!("{base}.name"), &g.name)?;
            unique(&|| format!("{base}.name"), &name)?;
            let from = self.node(&format!("{base}.from"), &g.from, &nodes)?;
            let to = self.node(&format!("{base}.to"), &g.to, &nodes)?;
            if from == to {
                return Err(self.err(format!("{base}.to"), format!("the gear joins `{}` to itself", g.from)));
            }
            let ratio = self.positive(&format!("{base}.ratio"), g.ratio)?;
            gears.push(Gear { name, from, to, ratio });
        }

        self.connected(&raw, &nodes, &elements, &gears)?;

        let propeller_node = match &raw.propeller {
            Some(p) => Some(self.node("propeller.node", &p.node, &nodes)?),
            None => None,
        };
        let speed_node = match raw.operating.as_ref().and_then(|o| o.speed_node.as_deref()) {
            Some(name) => self.node("operating.speed_node", name, &nodes)?,
            None => propeller_node.unwrap_or(0),
        };
        let speed_ratios = self.speed_ratios(&raw, speed_node, &nodes, &elements, &gears)?;

        let operating = match &raw.operating {
            Some(o) => Some(self.operating(o, speed_node, &nodes)?),
            None => None,
        };
        for (i, (table, j), keys, lumped) in sections {
            elements[i].stress = self.keyed(
                || format!("{table}[{j}]"),
                |base| self.shaft_stress(base, &keys, lumped, &elements[i], &operating, &speed_ratios),
            )?;
        }

        let propeller = match (&raw.propeller, propeller_node) {
            (Some(p), Some(node)) => Some(self.propeller(p, node, &operating, &speed_ratios)?),
            _ => None,
        };

        let mut excitations = Vec::new();
        for (i, x) in raw.excitation.iter().enumerate() {
            let base = format!("excitation[{i}]");
            excitations.push(Excitation {
                node: self.node(&format!("{base}.node"), &x.node, &nodes)?,
                order: self.positive(&format!("{base}.order"), x.order)?,
                amplitude: self.non_negative(&format!("{base}.amplitude"), x.amplitude)?,
                phase: self.finite(&format!("{base}.phase_deg"), x.phase_deg)?.to_radians(),
            });
        }

        let engine = match &raw.engine {
            Some(e) => Some(self.engine(e, &nodes, &operating, &speed_ratios)?),
            None => None,
        };
        let ice = match &raw.ice {
            Some(params) => Some(self.ice(params, &propeller, &operating, &speed_ratios, &raw)?),
            None => None,
        };
        let mut propeller = propeller;
        if let (Some(p), Some(prop_entry)) = (propeller.as_mut(), raw.propeller.as_ref()) {
            p.bollard_law_coefficient = match prop_entry.bollard_law_coefficient {
                Some(k) => Some(self.positive("propeller.bollard_law_coefficient", k)?),
                None => {
                    // absorbs the nominal torque at the bollard speed
                    let nominal = engine.as_ref().map(|e| e.nominal_torque).or_else(|| {
                        operating
                            .as_ref()
                            .and_then(|o| o.rated_power.map(|pw| pw / (o.rated_speed * speed_ratios[p.node])))
                    });
                    let rated = operating.as_ref().map(|o| o.rated_speed * speed_ratios[p.node]);
                    let bollard = match (&raw.ice, rated) {
                        (Some(ip), Some(w)) => {
                            ip.bollard_speed_rps(crate::model::rad_s_to_rpm(w)).ok().map(|n| 2.0 * PI * n)
                        }
                        (None, Some(w)) => Some(0.85 * w),
                        _ => None,
                    };
                    match (nominal, bollard) {
                        (Some(q), Some(w)) => Some(q / (w * w)),
                        _ => None,
                    }
                }
            };
        }

        let blade_order = match &raw.propeller {
            Some(p) => self.blade_order(p, &propeller, &operating)?,
            None => None,
        };

        let cylinders = match (&raw.cylinders, throws) {
            (Some(c), Some(t)) => {
                let load = self.engine_load(c, &t.engine, &raw, &propeller, &operating, &speed_ratios)?;
                Some(Self::cylinder_train(t, throw_nodes, connection, load))
            }
            _ => None,
        };

        Ok(Model {
            name: raw.name.trim().to_string(),
            source: self.file.to_string(),
            nodes,
            elements,
            gears,
            operating,
            propeller,
            blade_order,
            excitations,
            speed_ratios,
            engine,
            ice,
            ice_params: raw.ice.clone(),
            cylinders,
        })
    }

    /// Load a coupling's physical model: a path relative to the model file; for a bundled model, the bundled
    /// coupling file of that name.
    fn physical_model(&self, key: &str, path: &str) -> R<crate::coupling::hydraulic::HydraulicCoupling> {
        use crate::coupling::hydraulic::{BC_110_SOURCE, BC_110_TOML, HydraulicCoupling};
        let bundled = self.file.ends_with("(bundled)");
        let hc = if bundled && path == "bc_110_10_45.toml" {
            HydraulicCoupling::from_toml(BC_110_TOML, BC_110_SOURCE)?
        } else {
            let base = std::path::Path::new(self.file).parent().unwrap_or(std::path::Path::new("."));
            let full = base.join(path);
            let folder = if base.as_os_str().is_empty() { "." } else { base.to_str().unwrap_or("?") };
            let resolved = format!("`{path}` is resolved relative to the model file's folder `{folder}`");
            if !full.exists() {
                return Err(self.err(key, format!("{resolved}: `{}` does not exist", full.display())));
            }
            let same = |a: &std::path::Path, b: &std::path::Path| match (a.canonicalize(), b.canonicalize()) {
                (Ok(a), Ok(b)) => a == b,
                _ => false,
            };
            if same(&full, std::path::Path::new(self.file)) {
                return Err(self.err(
                    key,
                    format!(
                        "{resolved}: `{}` is this model file itself, not a coupling parameter file",
                        full.display()
                    ),
                ));
            }
            if !full.is_file() {
                return Err(self.err(key, format!("{resolved}: `{}` is not a regular file", full.display())));
            }
            HydraulicCoupling::from_file(&full).map_err(|e| match e {
                // a model file given where a coupling parameter file belongs: say so rather than list its keys
                InputError::Key { message, .. } if message.contains("unknown field `inertia`") => self.err(
                    key,
                    format!("{resolved}: `{}` is a model file, not a coupling parameter file", full.display()),
                ),
                e => e,
            })?
        };
        Ok(hc)
    }

    /// A physical model (from a file or given in code) with `cells` applied, checked against its catalogue data.
    fn physical_fit(
        &self,
        key: &str,
        hc: crate::coupling::hydraulic::HydraulicCoupling,
        cells: Option<usize>,
        cat: &CatalogueCoupling,
    ) -> R<crate::coupling::hydraulic::HydraulicCoupling> {
        let hc = match cells {
            Some(0) => return Err(self.err(key.replace("physical_model", "cells"), "must be ≥ 1, got 0")),
            Some(n) => hc.with_cells(n),
            None => hc,
        };
        // the physical model must describe the same coupling as the catalogue data
        let ks = hc.catalogue.static_stiffness;
        if (ks - cat.static_stiffness).abs() > 1e-6 * cat.static_stiffness {
            return Err(self.err(
                key,
                format!(
                    "its static stiffness ({} cells) is {ks} N·m/rad, the catalogue data here say {} N·m/rad",
                    hc.cells(),
                    cat.static_stiffness
                ),
            ));
        }
        Ok(hc)
    }

    fn engine(
        &self,
        e: &EngineEntry,
        nodes: &[Node],
        operating: &Option<Operating>,
        ratios: &[f64],
    ) -> R<crate::engine::Engine> {
        let node = self.node("engine.node", &e.node, nodes)?;
        let nominal = match (e.nominal_torque, operating) {
            (Some(t), _) => self.positive("engine.nominal_torque", t)?,
            (None, Some(Operating { rated_power: Some(p), rated_speed, .. })) => p / (rated_speed * ratios[node]),
            _ => {
                return Err(
                    self.err("engine.nominal_torque", "missing, and `operating.rated_power` is not given to derive it")
                );
            }
        };
        let limit = match e.torque_limit {
            Some(t) => self.positive("engine.torque_limit", t)?,
            None => nominal,
        };
        let kp = self.non_negative("engine.governor_proportional", e.governor_proportional)?;
        let ki = self.non_negative("engine.governor_integral", e.governor_integral)?;
        let aw = match e.antiwindup_time {
            Some(t) => self.positive("engine.antiwindup_time", t)?,
            None => 0.5,
        };
        let ramps = match e.schedule.as_deref() {
            None | Some("steps") => false,
            Some("ramps") => true,
            Some(other) => {
                return Err(self.err("engine.schedule", format!("must be \"steps\" or \"ramps\", got \"{other}\"")));
            }
        };
        if e.speed_schedule.is_empty() {
            return Err(self.err("engine.speed_schedule", "needs at least one [time, rpm] point"));
        }
        let mut points = Vec::new();
        for (i, &[t, rpm]) in e.speed_schedule.iter().enumerate() {
            let key = format!("engine.speed_schedule[{i}]");
            let t = self.non_negative(&key, t)?;
            let rpm = self.non_negative(&key, rpm)?;
            if let Some(&(tp, _)) = points.last()
                && t <= tp
            {
                return Err(self.err(key, format!("times must increase, got {t} s after {tp} s")));
            }
            points.push((t, rpm_to_rad_s(rpm)));
        }
        Ok(crate::engine::Engine {
            node,
            nominal_torque: nominal,
            torque_limit: limit,
            proportional: kp,
            integral: ki,
            antiwindup_time: aw,
            schedule: crate::engine::SpeedSchedule { points, ramps },
        })
    }

    pub(crate) fn ice(
        &self,
        params: &crate::ice::IceParams,
        propeller: &Option<Propeller>,
        operating: &Option<Operating>,
        ratios: &[f64],
        _raw: &ModelFile,
    ) -> R<crate::ice::IceLoad> {
        // the time domain needs to know when the sequence may begin; a silent default hid a model's missing key
        if params.start_time.is_none() && params.start_angle_deg.is_none() {
            return Err(self.err(
                "ice.start_time",
                "missing: give `start_time` [s] or `start_angle_deg` [deg] (one of the two is required: the earliest \
                 first contact)",
            ));
        }
        let p =
            propeller.as_ref().ok_or_else(|| self.err("propeller", "missing: the [ice] load needs the propeller"))?;
        let o =
            operating.as_ref().ok_or_else(|| self.err("operating", "missing: the [ice] load needs the rated speed"))?;
        let z = o
            .blades
            .ok_or_else(|| self.err("operating.blades", "missing: the [ice] load needs the number of blades"))?;
        let rule = crate::ice::RulePropeller::try_from(&p.geometry).map_err(|e| e.into_input_error(self.file))?;
        let rated_rpm = crate::model::rad_s_to_rpm(o.rated_speed * ratios[p.node]);
        params.build(&rule, rated_rpm, z).map_err(|e| e.into_input_error(self.file))
    }

    fn operating(&self, o: &OperatingEntry, speed_node: usize, nodes: &[Node]) -> R<Operating> {
        let rated = self.positive("operating.rated_speed_rpm", o.rated_speed_rpm)?;
        let min = self.non_negative("operating.min_speed_rpm", o.min_speed_rpm)?;
        let max = self.positive("operating.max_speed_rpm", o.max_speed_rpm)?;
        if min > max {
            return Err(
                self.err("operating.min_speed_rpm", format!("must not exceed max_speed_rpm = {max}, got {min}"))
            );
        }
        let rated_power = match o.rated_power {
            Some(p) => Some(self.positive("operating.rated_power", p)?),
            None => None,
        };
        if o.blades == Some(0) {
            return Err(self.err("operating.blades", "must be ≥ 1, got 0"));
        }
        let mut engine_orders = Vec::new();
        for (i, &k) in o.engine_orders.iter().enumerate() {
            engine_orders.push(self.positive(&format!("operating.engine_orders[{i}]"), k)?);
        }
        let engine_node = match o.engine_node.as_deref() {
            Some(name) => self.node("operating.engine_node", name, nodes)?,
            None => speed_node,
        };
        Ok(Operating {
            rated_speed: rpm_to_rad_s(rated),
            min_speed: rpm_to_rad_s(min),
            max_speed: rpm_to_rad_s(max),
            rated_power,
            blades: o.blades,
            engine_orders,
            speed_node,
            engine_node,
        })
    }

    fn propeller(
        &self,
        p: &PropellerEntry,
        node: usize,
        operating: &Option<Operating>,
        ratios: &[f64],
    ) -> R<Propeller> {
        let opt = |key: &str, v: Option<f64>| -> R<Option<f64>> {
            match v {
                Some(x) => Ok(Some(self.positive(&format!("propeller.{key}"), x)?)),
                None => Ok(None),
            }
        };
        let geometry = PropellerGeometry {
            diameter: opt("diameter", p.diameter)?,
            hub_diameter: opt("hub_diameter", p.hub_diameter)?,
            pitch_07: opt("pitch_07", p.pitch_07)?,
            thickness_07: opt("thickness_07", p.thickness_07)?,
        };
        if let (Some(d), Some(h)) = (geometry.diameter, geometry.hub_diameter)
            && h >= d
        {
            {
                return Err(self.err("propeller.hub_diameter", format!("must be smaller than diameter = {d}, got {h}")));
            }
        }
        let law_coefficient = match (p.law_coefficient, operating) {
            (Some(k), _) => self.non_negative("propeller.law_coefficient", k)?,
            (None, Some(Operating { rated_power: Some(power), rated_speed, .. })) => {
                let w = rated_speed * ratios[node];
                power / (w * w * w)
            }
            (None, _) => {
                return Err(self.err(
                    "propeller.law_coefficient",
                    "missing, and `operating.rated_power` is not given to derive it (Q = k·ω² absorbing the rated power at rated speed)",
                ));
            }
        };
        Ok(Propeller { node, law_coefficient, bollard_law_coefficient: None, geometry })
    }

    /// `propeller.blade_order_excitation` and its phase: a fraction in 0 … 1 of a non-zero propeller law, with
    /// the blades of `[operating]`.
    fn blade_order(
        &self,
        p: &PropellerEntry,
        propeller: &Option<Propeller>,
        operating: &Option<Operating>,
    ) -> R<Option<BladeOrder>> {
        const KEY: &str = "propeller.blade_order_excitation";
        let Some(fraction) = p.blade_order_excitation else {
            if p.blade_order_phase_deg.is_some() {
                return Err(self.err(
                    "propeller.blade_order_phase_deg",
                    "given without `propeller.blade_order_excitation`, the amplitude it is the phase of",
                ));
            }
            return Ok(None);
        };
        let fraction = self.non_negative(KEY, fraction)?;
        if fraction > 1.0 {
            return Err(self.err(KEY, format!("must be ≤ 1 (a fraction of the mean propeller torque), got {fraction}")));
        }
        let blades = operating.as_ref().and_then(|o| o.blades).ok_or_else(|| {
            self.err(
                KEY,
                "needs `operating.blades`, the number of blades Z (the harmonic's order per propeller revolution), \
                 which is not given",
            )
        })?;
        if let Some(pr) = propeller
            && pr.law_coefficient == 0.0
            && fraction > 0.0
        {
            return Err(self.err(
                KEY,
                "needs a propeller law: `propeller.law_coefficient` is 0, so the mean propeller torque the fraction \
                 is of is 0 at every speed",
            ));
        }
        let phase = self.finite("propeller.blade_order_phase_deg", p.blade_order_phase_deg.unwrap_or(0.0))?;
        Ok(Some(BladeOrder { blades, fraction, phase: phase.to_radians() }))
    }

    fn connected(&self, _raw: &ModelFile, nodes: &[Node], elements: &[Element], gears: &[Gear]) -> R<()> {
        let n = nodes.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        let mut join = |a: usize, b: usize| {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            parent[ra] = rb;
        };
        for e in elements {
            if let (End::Node(a), End::Node(b)) = (e.from, e.to) {
                join(a, b);
            }
        }
        for g in gears {
            join(g.from, g.to);
        }
        let root = find(&mut parent, 0);
        let parts = (0..n).filter(|&i| find(&mut parent, i) == i).count();
        if let Some(i) = (0..n).find(|&i| find(&mut parent, i) != root) {
            return Err(self.err(
                format!("inertia[{i}].name"),
                format!(
                    "node `{}` is not connected to `{}`: the drive train falls into {parts} separate parts (ground does not join parts)",
                    nodes[i].name,
                    nodes[0].name
                ),
            ));
        }
        Ok(())
    }

    /// Steady speed of each node relative to `speed_node`, propagated through elements (ratio 1) and gears.
    fn speed_ratios(
        &self,
        _raw: &ModelFile,
        speed_node: usize,
        nodes: &[Node],
        elements: &[Element],
        gears: &[Gear],
    ) -> R<Vec<f64>> {
        let n = nodes.len();
        // adjacency: (neighbour, factor, gear index if any) with ω_neighbour = factor·ω_self
        let mut adj: Vec<Vec<(usize, f64, Option<usize>)>> = vec![Vec::new(); n];
        for e in elements {
            if let (End::Node(a), End::Node(b)) = (e.from, e.to) {
                adj[a].push((b, 1.0, None));
                adj[b].push((a, 1.0, None));
            }
        }
        for (gi, g) in gears.iter().enumerate() {
            adj[g.from].push((g.to, 1.0 / g.ratio, Some(gi)));
            adj[g.to].push((g.from, g.ratio, Some(gi)));
        }
        let mut ratio = vec![f64::NAN; n];
        ratio[speed_node] = 1.0;
        let mut stack = vec![speed_node];
        while let Some(i) = stack.pop() {
            for &(j, f, gear) in &adj[i] {
                let want = ratio[i] * f;
                if ratio[j].is_nan() {
                    ratio[j] = want;
                    stack.push(j);
                } else if (ratio[j] - want).abs() > 1e-12 * want.abs() {
                    let key = gear.map_or_else(|| "gear".to_string(), |g| format!("gear[{g}].ratio"));
                    return Err(self.err(
                        key,
                        format!(
                            "gear ratios are inconsistent around a loop: node `{}` would turn at both {:.6} and {:.6} times the speed of `{}`",
                            nodes[j].name, ratio[j], want, nodes[speed_node].name
                        ),
                    ));
                }
            }
        }
        Ok(ratio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Read in pieces, a file reads as the whole file does, or is left to the whole file.
    #[test]
    fn a_file_in_pieces_reads_as_the_whole_or_is_left_to_it() {
        let chain = "name = \"c\"\n[[inertia]]\nname = \"a\"\ninertia = 1.0\n[operating]\nrated_speed_rpm = 100.0\n\
                     min_speed_rpm = 50.0\nmax_speed_rpm = 110.0\n[[inertia]]\nname = \"b\"\ninertia = 2\n\
                     [[shaft]]\nname = \"s\"\nfrom = \"a\"\nto = \"b\"\nstiffness = 1e6\n";
        let raw = read_in_pieces(chain).expect("a plain chain is read in pieces");
        assert_eq!(format!("{raw:?}"), format!("{:?}", toml::from_str::<ModelFile>(chain).unwrap()));
        // a `[` line inside a multi-line string that the rest would close again, a sub-table of an element, a
        // header written otherwise, an unknown key, a `[` line inside an element's array: left to the whole file
        let sub_table = format!("{chain}[inertia.x]\ny = 1\n");
        let other_header = chain.replace("[[shaft]]", "[[ shaft ]]");
        let unknown = chain.replace("stiffness = 1e6", "stiffness = 1e6\nstifness = 1");
        let array = chain.replace("inertia = 2", "inertia = [\n[2]]");
        let string = "name = '''\n[[inertia]]\nname = \"a\"\ninertia = 1.0\n[operating]\nx = '''\n";
        for text in [string, &sub_table, &other_header, &unknown, &array] {
            assert!(read_in_pieces(text).is_none(), "{text}");
        }
    }
}
