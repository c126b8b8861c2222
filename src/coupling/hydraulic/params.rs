//! The coupling parameter file (TOML): catalogue data, measured geometry, spring, oil, slit and limiter, each
//! value with its source; the derived values (thesis eqs A.1–A.8, A.11) are computed, not typed in.

use super::oil::{Oil, SlitLaw, SlitLawKind};
use crate::coupling::CatalogueCoupling;
use crate::error::InputError;
use serde::Deserialize;

/// `[catalogue]`: manufacturer data (thesis Table A.1, Geislinger 2013).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalogueSection {
    /// C_Tstat [N·m/rad].
    pub static_stiffness: f64,
    /// ω0 [rad/s].
    pub characteristic_frequency: f64,
    /// T_KN [N·m].
    pub nominal_torque: f64,
    /// J1 [kg·m²].
    pub inner_inertia: f64,
    /// J2 [kg·m²].
    pub outer_inertia: f64,
    /// ΔK_r, the radial clearance (the slit height) \[m\].
    pub radial_clearance: f64,
    /// Width of the spring pack w \[m\].
    pub spring_width: f64,
    /// External diameter D \[m\] (reported).
    #[serde(default)]
    pub outer_diameter: Option<f64>,
    /// Coupling width B \[m\] (reported).
    #[serde(default)]
    pub coupling_width: Option<f64>,
    /// Permissible damping torque per pressure T_d,p [N·m/Pa] (3620 N·m/bar; reported).
    #[serde(default)]
    pub damping_torque_per_pressure: Option<f64>,
    /// Twist at nominal torque \[rad\] (reported).
    #[serde(default)]
    pub nominal_twist: Option<f64>,
}

/// `[geometry]`: dimensions measured from the scaled catalogue drawing (thesis Table A.2).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySection {
    /// Number of spring/chamber cells n_cell.
    pub cells: usize,
    /// r1, inner radius of the chamber (the spring's contact with the inner star) \[m\].
    pub inner_radius: f64,
    /// r2, outer radius of the chamber (the spring's clamp in the outer member) \[m\].
    pub outer_radius: f64,
    /// h1, spring height at the inner end \[m\].
    pub spring_height_inner: f64,
    /// h2, spring height at the outer end \[m\].
    pub spring_height_outer: f64,
    /// h of the uniform spring model \[m\]; default the mean (h1 + h2)/2 (eq A.2).
    #[serde(default)]
    pub spring_height: Option<f64>,
    /// Choose h so that the springs alone (free oil) have the catalogue's C_Tstat (computed at load time, by
    /// the closed form of [`super::statics`]); excludes `spring_height`.
    #[serde(default)]
    pub calibrate_spring_height: bool,
    /// D_Lim, distance between the twist limiter and the spring \[m\].
    pub limiter_gap: f64,
    /// L_Bump, length of the twist limiter \[m\].
    pub limiter_length: f64,
    /// h_Bump, height of the twist limiter \[m\].
    pub limiter_height: f64,
    /// r_Bump, distance from the limiter's centre to r1 \[m\].
    pub limiter_offset: f64,
    /// φ_lim, twist at which the limiter engages \[rad\].
    pub max_twist: f64,
    /// A_T, tangential projection of the moving chamber wall \[m²\]; default (r2 − r1)·w (eq A.6).
    #[serde(default)]
    pub wall_area: Option<f64>,
    /// r_P, radius of the wall's centre \[m\]; default r1 + (r2 − r1)/2 (eq A.7).
    #[serde(default)]
    pub wall_radius: Option<f64>,
}

/// `[spring]`: material and modal model (thesis Table A.4, §3.2).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSection {
    /// E \[Pa\].
    pub youngs_modulus: f64,
    /// ρ [kg/m³].
    pub density: f64,
    /// Modal damping ratio ξ of the retained flexible modes [-].
    #[serde(default = "default_xi")]
    pub modal_damping_ratio: f64,
    /// Retained flexible modes N (the rest is the exact residual flexibility).
    #[serde(default)]
    pub modes: usize,
    /// Pressure load points i along the spring (segment centres).
    #[serde(default = "default_points")]
    pub load_points: usize,
    /// `exact` constraints (default) or a `stiff` connection at the tip and the clamp.
    #[serde(default)]
    pub connection: ConnectionKind,
    /// Stiff connection: tip translation stiffness [N/m] (default K_bump/(n·r1²)).
    #[serde(default)]
    pub tip_stiffness: Option<f64>,
    /// Stiff connection: clamp translation stiffness [N/m] (default K_bump/(n·r2²)).
    #[serde(default)]
    pub clamp_stiffness: Option<f64>,
    /// Stiff connection: clamp rotation stiffness [N·m/rad] (default K_bump/n).
    #[serde(default)]
    pub clamp_rotation_stiffness: Option<f64>,
}

fn default_xi() -> f64 {
    0.01
}
fn default_points() -> usize {
    10
}

/// How the spring is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ConnectionKind {
    /// Exact constraints: w(0) = r1θ1, w(L) = r2θ2, w'(L) = θ2.
    #[default]
    Exact,
    /// Springs at the tip and the clamp (thesis §3.5).
    Stiff,
}

/// `[oil]` (thesis §4.1; Castrol 2012, Hodges 1996).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OilSection {
    /// ρ [kg/m³].
    pub density: f64,
    /// ν [m²/s].
    pub kinematic_viscosity: f64,
    /// β \[Pa\].
    pub bulk_modulus: f64,
    /// Entrained air volume fraction at the mean pressure [-].
    #[serde(default)]
    pub air_fraction: f64,
    /// Cavitation-nucleus gas fraction (keeps the vapour-pressure floor without air) [-].
    #[serde(default = "default_nucleus")]
    pub nucleus_fraction: f64,
    /// Vapour pressure (absolute) \[Pa\].
    pub vapour_pressure: f64,
    /// Mean chamber (supply) pressure (absolute) \[Pa\].
    pub mean_pressure: f64,
}

fn default_nucleus() -> f64 {
    1e-7
}

/// `[slit]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlitSection {
    /// Flow law.
    #[serde(default)]
    pub law: SlitLawKind,
    /// Discharge coefficient C_d (0 < C_d ≤ 1; 0 closes the slit) [-]; excludes `effective_area`.
    #[serde(default)]
    pub discharge_coefficient: Option<f64>,
    /// Effective orifice area C_d·A of the slit \[m²\] (the value `torvib calibrate` fits: the drawing's
    /// ΔK_r·w need not be the whole flow path); excludes `discharge_coefficient`.
    #[serde(default)]
    pub effective_area: Option<f64>,
    /// Slit length ℓ in the flow direction \[m\]; default the spring height h.
    #[serde(default)]
    pub length: Option<f64>,
    /// Pressure range of the arctan fit / the orifice regularisation scale \[Pa\].
    #[serde(default = "default_fit")]
    pub fit_pressure: f64,
}

fn default_fit() -> f64 {
    5e6
}

/// `[limiter]` (thesis §4.1.2, eq A.11 corrected).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimiterSection {
    /// Fraction of the bar estimate K_max = n·r_B²·A_B·E/L_B used as contact stiffness [-] (thesis: 1/3).
    #[serde(default = "default_fraction")]
    pub stiffness_fraction: f64,
    /// Contact damping per unit stiffness b/K \[s\] (thesis: 1e-5).
    #[serde(default = "default_damping")]
    pub damping_per_stiffness: f64,
}

fn default_fraction() -> f64 {
    1.0 / 3.0
}
fn default_damping() -> f64 {
    1e-5
}

impl Default for LimiterSection {
    fn default() -> Self {
        LimiterSection { stiffness_fraction: default_fraction(), damping_per_stiffness: default_damping() }
    }
}

impl CatalogueSection {
    /// The catalogue data `catalogue` with the slit's radial clearance ΔK_r \[m\] and the spring width w \[m\],
    /// without the reported extras (the file's defaults).
    pub fn new(catalogue: &CatalogueCoupling, radial_clearance: f64, spring_width: f64) -> Self {
        CatalogueSection {
            static_stiffness: catalogue.static_stiffness,
            characteristic_frequency: catalogue.characteristic_frequency,
            nominal_torque: catalogue.nominal_torque,
            inner_inertia: catalogue.inner_inertia,
            outer_inertia: catalogue.outer_inertia,
            radial_clearance,
            spring_width,
            outer_diameter: None,
            coupling_width: None,
            damping_torque_per_pressure: None,
            nominal_twist: None,
        }
    }
}

impl SpringSection {
    /// A spring of Young's modulus `youngs_modulus` E \[Pa\] and density ρ [kg/m³] with the file's defaults
    /// (ξ = 0.01, no retained flexible modes, 10 load points, exact constraints).
    pub fn new(youngs_modulus: f64, density: f64) -> Self {
        SpringSection {
            youngs_modulus,
            density,
            modal_damping_ratio: default_xi(),
            modes: 0,
            load_points: default_points(),
            connection: ConnectionKind::default(),
            tip_stiffness: None,
            clamp_stiffness: None,
            clamp_rotation_stiffness: None,
        }
    }
}

impl OilSection {
    /// Oil of density ρ [kg/m³], kinematic viscosity ν [m²/s], bulk modulus β \[Pa\], vapour and mean chamber
    /// pressures (absolute) \[Pa\], with the file's defaults (no entrained air, nucleus fraction 1e-7).
    pub fn new(
        density: f64,
        kinematic_viscosity: f64,
        bulk_modulus: f64,
        vapour_pressure: f64,
        mean_pressure: f64,
    ) -> Self {
        OilSection {
            density,
            kinematic_viscosity,
            bulk_modulus,
            air_fraction: 0.0,
            nucleus_fraction: default_nucleus(),
            vapour_pressure,
            mean_pressure,
        }
    }
}

impl SlitSection {
    /// A slit given by its discharge coefficient C_d [-], with the file's defaults (laminar-turbulent law,
    /// length h, fit pressure 5e6 Pa).
    pub fn with_discharge_coefficient(discharge_coefficient: f64) -> Self {
        SlitSection {
            law: SlitLawKind::default(),
            discharge_coefficient: Some(discharge_coefficient),
            effective_area: None,
            length: None,
            fit_pressure: default_fit(),
        }
    }

    /// A slit given by its effective orifice area C_d·A \[m²\], with the file's defaults otherwise.
    pub fn with_effective_area(effective_area: f64) -> Self {
        SlitSection {
            discharge_coefficient: None,
            effective_area: Some(effective_area),
            ..Self::with_discharge_coefficient(0.0)
        }
    }
}

/// The whole coupling parameter file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingFile {
    /// Name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Catalogue data.
    #[serde(deserialize_with = "crate::input::strict::table")]
    pub catalogue: CatalogueSection,
    /// Geometry.
    #[serde(deserialize_with = "crate::input::strict::table")]
    pub geometry: GeometrySection,
    /// Spring.
    #[serde(deserialize_with = "crate::input::strict::table")]
    pub spring: SpringSection,
    /// Oil.
    #[serde(deserialize_with = "crate::input::strict::table")]
    pub oil: OilSection,
    /// Slit.
    #[serde(deserialize_with = "crate::input::strict::table")]
    pub slit: SlitSection,
    /// Limiter.
    #[serde(default, deserialize_with = "crate::input::strict::table")]
    pub limiter: LimiterSection,
}

/// A validated physical model of a Geislinger coupling (all SI).
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicCoupling {
    /// Name.
    pub name: String,
    /// Source file (for messages).
    pub source: String,
    /// Catalogue data (stiffness, ω0, T_KN, J1, J2).
    pub catalogue: CatalogueCoupling,
    /// Radial clearance ΔK_r (slit height) \[m\].
    pub radial_clearance: f64,
    /// Spring width w \[m\].
    spring_width: f64,
    /// Reported catalogue extras: D, B, T_d,p, φ_nominal.
    pub catalogue_extras: [Option<f64>; 4],
    /// n_cell [-].
    cells: usize,
    /// r1 \[m\].
    inner_radius: f64,
    /// r2 \[m\].
    outer_radius: f64,
    /// h of the uniform spring \[m\].
    spring_height: f64,
    /// Whether h was calibrated to C_Tstat at load time.
    pub spring_height_calibrated: bool,
    /// h1, h2 \[m\].
    pub spring_heights_measured: [f64; 2],
    /// D_Lim, L_Bump, h_Bump, r_Bump offset \[m\].
    pub limiter_geometry: [f64; 4],
    /// φ_lim \[rad\].
    pub max_twist: f64,
    /// A_T \[m²\].
    pub wall_area: f64,
    /// r_P \[m\].
    pub wall_radius: f64,
    /// E \[Pa\].
    youngs_modulus: f64,
    /// ρ_spring [kg/m³].
    spring_density: f64,
    /// ξ [-].
    modal_damping_ratio: f64,
    /// N [-].
    modes: usize,
    /// i [-].
    load_points: usize,
    /// Connection: None = exact; Some([tip N/m, clamp N/m, clamp N·m/rad]).
    pub connection: Option<[f64; 3]>,
    /// Oil.
    pub oil: Oil,
    /// Slit law kind.
    pub slit_law: SlitLawKind,
    /// C_d [-]: the apparent discharge coefficient C_d·A/(ΔK_r·w) when the file gives the effective area.
    pub discharge_coefficient: f64,
    /// Effective orifice area C_d·A of the slit's turbulent (orifice) loss \[m²\].
    pub orifice_area: f64,
    /// Slit length ℓ \[m\].
    pub slit_length: f64,
    /// Fit/regularisation pressure \[Pa\].
    pub fit_pressure: f64,
    /// Limiter stiffness fraction [-].
    pub limiter_fraction: f64,
    /// Limiter damping per stiffness \[s\].
    pub limiter_damping_per_stiffness: f64,
    /// Private, so that a `HydraulicCoupling` is made only by [`HydraulicCoupling::from_sections`] (and the file
    /// readers built on it): the `expect`s on the validated dimensions ([`HydraulicCoupling::beam`]) rest on it.
    checked: Checked,
}

/// The mark of a coupling that went through the validation (a private, empty field).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Checked;

impl HydraulicCoupling {
    /// Read and validate a coupling parameter file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, InputError> {
        let file = path.display().to_string();
        let text = crate::input::read::read_text(path, crate::input::read::MAX_MODEL_FILE_BYTES)?;
        Self::from_toml(&text, &file)
    }

    /// Parse and validate coupling parameter text.
    pub fn from_toml(text: &str, source: &str) -> Result<Self, InputError> {
        if text.lines().all(|l| l.trim().is_empty() || l.trim_start().starts_with('#')) {
            return Err(InputError::key(source, "name", "missing: the file is empty or only comments"));
        }
        let de = toml::Deserializer::parse(text).map_err(|e| crate::input::syntax_error(text, source, &e))?;
        let raw: CouplingFile =
            serde_path_to_error::deserialize(de).map_err(|e| crate::input::structure_error(text, source, e))?;
        Self::from_sections(raw, source)
    }

    /// Validate the sections of a coupling parameter file written in code: the checks of
    /// [`HydraulicCoupling::from_toml`], with its messages; `source` names the coupling in them (e.g.
    /// `"<builder>"`). This and the file readers are the only ways to make a `HydraulicCoupling`, so every one
    /// met the checks. The spring's and the cells' dimensions are private (read them by their methods) and change
    /// only through the `with_*` copies, which keep the beam a beam; [`HydraulicCoupling::try_with_spring_height`]
    /// applies the file's full checks to a value from a user.
    ///
    /// ```
    /// use torvib::coupling::hydraulic::{HydraulicCoupling, bc_110, params::CouplingFile};
    /// let text = torvib::coupling::hydraulic::BC_110_TOML;
    /// let sections: CouplingFile = toml::from_str(text).unwrap();
    /// let c = HydraulicCoupling::from_sections(sections, torvib::coupling::hydraulic::BC_110_SOURCE).unwrap();
    /// assert_eq!(c, bc_110());
    /// ```
    pub fn from_sections(sections: CouplingFile, source: &str) -> Result<Self, InputError> {
        validate(sections, source)
    }

    /// A copy with another spring height h \[m\], checked as the file's `geometry.spring_height` is (positive,
    /// thinner than the cell pitch 2π·r1/n, shorter than the spring length r2 − r1); the error names that key.
    pub fn try_with_spring_height(&self, h: f64) -> Result<Self, InputError> {
        let h = check_spring_height(
            &self.source,
            "geometry.spring_height",
            h,
            self.inner_radius,
            self.outer_radius,
            self.cells,
        )?;
        Ok(self.with_spring_height(h))
    }

    // The spring's and the cells' dimensions are private: `beam`'s and the cell model's `expect`s rest on
    // them; they change only through the checked copies below.

    /// Spring width w \[m\].
    pub fn spring_width(&self) -> f64 {
        self.spring_width
    }

    /// n_cell [-].
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// r1 \[m\].
    pub fn inner_radius(&self) -> f64 {
        self.inner_radius
    }

    /// r2 \[m\].
    pub fn outer_radius(&self) -> f64 {
        self.outer_radius
    }

    /// h of the uniform spring \[m\].
    pub fn spring_height(&self) -> f64 {
        self.spring_height
    }

    /// E \[Pa\].
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// ρ_spring [kg/m³].
    pub fn spring_density(&self) -> f64 {
        self.spring_density
    }

    /// ξ [-].
    pub fn modal_damping_ratio(&self) -> f64 {
        self.modal_damping_ratio
    }

    /// N [-].
    pub fn modes(&self) -> usize {
        self.modes
    }

    /// i [-].
    pub fn load_points(&self) -> usize {
        self.load_points
    }

    /// Effective spring length L = r2 − r1 (eq A.1) \[m\].
    pub fn spring_length(&self) -> f64 {
        self.outer_radius - self.inner_radius
    }

    /// Spring profile area A = h·w (eq A.3) \[m²\].
    pub fn spring_area(&self) -> f64 {
        self.spring_height * self.spring_width
    }

    /// Second moment of the profile I = w·h³/12 (eq A.4) \[m⁴\].
    pub fn second_moment(&self) -> f64 {
        self.spring_width * self.spring_height.powi(3) / 12.0
    }

    /// Slit area A_slit = ΔK_r·w (eq A.5) \[m²\].
    pub fn slit_area(&self) -> f64 {
        self.radial_clearance * self.spring_width
    }

    /// Initial chamber volume V0 = (L·(D_Lim + L_Bump)/2 − L_Bump·h_Bump)·w (eq A.8) \[m³\].
    pub fn chamber_volume(&self) -> f64 {
        let [gap, len, height, _] = self.limiter_geometry;
        (self.spring_length() * (gap + len) * 0.5 - len * height) * self.spring_width
    }

    /// Radius of the limiter's centre r_B = r1 + r_Bump \[m\].
    pub fn limiter_radius(&self) -> f64 {
        self.inner_radius + self.limiter_geometry[3]
    }

    /// Bar estimate of the limiter's stiffness K_max = n·r_B²·A_B·E/L_B, A_B = h_Bump·w (eq A.11 with the
    /// missing factor r_B restored, DESIGN.md errata) [N·m/rad].
    pub fn limiter_stiffness_max(&self) -> f64 {
        let [_, len, height, _] = self.limiter_geometry;
        let rb = self.limiter_radius();
        self.cells as f64 * rb * rb * height * self.spring_width * self.youngs_modulus / len
    }

    /// Contact stiffness of the limiter (the whole coupling) [N·m/rad].
    pub fn limiter_stiffness(&self) -> f64 {
        self.limiter_fraction * self.limiter_stiffness_max()
    }

    /// Contact damping of the limiter (the whole coupling) [N·m·s/rad].
    pub fn limiter_damping(&self) -> f64 {
        self.limiter_damping_per_stiffness * self.limiter_stiffness()
    }

    /// The slit flow law.
    pub fn slit(&self) -> SlitLaw {
        SlitLaw::new(
            self.slit_law,
            &self.oil,
            self.radial_clearance,
            self.spring_width,
            self.slit_length,
            self.orifice_area,
            self.fit_pressure,
        )
    }

    /// The spring as a free-free Euler–Bernoulli beam.
    ///
    /// # Panics
    ///
    /// Never for a coupling as validated, or as changed by [`HydraulicCoupling::try_with_spring_height`]; only
    /// when a public dimension (r1, r2, h, w, E, ρ) was overwritten by hand with a value the file would refuse.
    pub fn beam(&self) -> crate::coupling::hydraulic::beam::FreeFreeBeam {
        crate::coupling::hydraulic::beam::FreeFreeBeam::new(
            self.spring_length(),
            self.youngs_modulus * self.second_moment(),
            self.spring_density * self.spring_area(),
        )
        .expect("validated spring dimensions")
    }

    /// A copy with another spring height h \[m\] (the slit length follows where it is h). For studies and
    /// calibrations that stay near a validated h; a value from a user goes through
    /// [`HydraulicCoupling::try_with_spring_height`], which applies the file's checks.
    ///
    /// # Panics
    /// When h is not positive and finite: the spring would not be a beam.
    pub fn with_spring_height(&self, h: f64) -> Self {
        assert!(h.is_finite() && h > 0.0, "spring height must be positive and finite, got {h} m");
        let mut c = self.clone();
        let old = c.spring_height;
        c.spring_height = h;
        if (c.slit_length - old).abs() <= 1e-15 * old {
            c.slit_length = h;
        }
        c
    }

    /// A copy with another discharge coefficient C_d [-] (the effective area C_d·ΔK_r·w follows).
    pub fn with_discharge_coefficient(&self, cd: f64) -> Self {
        let mut c = self.clone();
        c.discharge_coefficient = cd;
        c.orifice_area = cd * c.slit_area();
        c
    }

    /// A copy with another effective orifice area C_d·A \[m²\] (the apparent C_d follows).
    pub fn with_orifice_area(&self, area: f64) -> Self {
        let mut c = self.clone();
        c.orifice_area = area;
        c.discharge_coefficient = area / c.slit_area();
        c
    }

    /// A copy with other spring radii r1 < r2 \[m\] (the spring length L = r2 − r1 follows); for studies of the
    /// geometry near a validated coupling.
    ///
    /// # Panics
    /// Unless 0 < r1 < r2, both finite: the spring would have no length.
    pub fn with_radii(&self, inner_radius: f64, outer_radius: f64) -> Self {
        assert!(
            inner_radius.is_finite() && outer_radius.is_finite() && 0.0 < inner_radius && inner_radius < outer_radius,
            "spring radii must satisfy 0 < r1 < r2, got r1 = {inner_radius} m, r2 = {outer_radius} m"
        );
        let mut c = self.clone();
        c.inner_radius = inner_radius;
        c.outer_radius = outer_radius;
        c
    }

    /// A copy with `modes` retained flexible spring modes of modal damping ratio `damping_ratio` ξ [-].
    ///
    /// # Panics
    /// Beyond the file's limits (`spring.modes` ≤ 50, `spring.modal_damping_ratio` finite and ≥ 0).
    pub fn with_spring_modes(&self, modes: usize, damping_ratio: f64) -> Self {
        assert!(modes <= 50, "at most 50 spring modes, got {modes}");
        assert!(
            damping_ratio.is_finite() && damping_ratio >= 0.0,
            "modal damping ratio must be ≥ 0, got {damping_ratio}"
        );
        let mut c = self.clone();
        c.modes = modes;
        c.modal_damping_ratio = damping_ratio;
        c
    }

    /// A copy with another number of cells (stiffness and nominal torque of the catalogue scaled with it).
    ///
    /// # Panics
    /// When `cells` is 0 (the command line and the files refuse it first).
    pub fn with_cells(&self, cells: usize) -> Self {
        assert!(cells >= 1, "a coupling has at least one cell");
        let mut c = self.clone();
        let f = cells as f64 / self.cells as f64;
        c.catalogue.static_stiffness *= f;
        c.catalogue.nominal_torque *= f;
        c.cells = cells;
        c
    }

    /// The derived values of thesis Table A.3 and eq A.11: (symbol, value, unit, equation).
    pub fn derived_values(&self) -> Vec<(&'static str, f64, &'static str, &'static str)> {
        vec![
            ("L_spring", self.spring_length(), "m", "A.1"),
            ("h_spring", self.spring_height, "m", "A.2"),
            ("A_spring", self.spring_area(), "m²", "A.3"),
            ("I_profile", self.second_moment(), "m⁴", "A.4"),
            ("A_slit", self.slit_area(), "m²", "A.5"),
            ("A_T", self.wall_area, "m²", "A.6"),
            ("r_P", self.wall_radius, "m", "A.7"),
            ("V_0", self.chamber_volume(), "m³", "A.8"),
            ("K_max", self.limiter_stiffness_max(), "N·m/rad", "A.11 (corrected)"),
            ("K_bump", self.limiter_stiffness(), "N·m/rad", "§4.1.2"),
        ]
    }
}

/// A spring height h \[m\] that fits its cell: in the magnitude range, thinner than the pitch 2π·r1/n at the
/// inner radius and shorter than the spring r2 − r1 (r1 < r2 and n ≥ 1 already checked); `key` is named.
fn check_spring_height(source: &str, key: &str, h: f64, r1: f64, r2: f64, cells: usize) -> Result<f64, InputError> {
    let err = |msg: String| InputError::key(source, key, msg);
    let (lo, hi) = crate::input::MAGNITUDE_RANGE;
    if !(h.is_finite() && (lo..=hi).contains(&h)) {
        return Err(err(format!("must be a finite number in {lo:e} … {hi:e}, got {h}")));
    }
    let pitch = 2.0 * std::f64::consts::PI * r1 / cells as f64;
    if h >= pitch {
        return Err(err(format!("spring height {h} m does not fit: the cell pitch at r1 is 2π·r1/n = {pitch:.6} m")));
    }
    if h >= r2 - r1 {
        return Err(err(format!("spring height {h} m is not smaller than the spring length {} m", r2 - r1)));
    }
    Ok(h)
}

fn validate(raw: CouplingFile, source: &str) -> Result<HydraulicCoupling, InputError> {
    let err = |key: &str, msg: String| InputError::key(source, key, msg);
    // the model files' magnitude bound: nothing computed from these numbers may overflow
    let (lo, hi) = crate::input::MAGNITUDE_RANGE;
    let pos = |key: &str, v: f64| -> Result<f64, InputError> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(err(key, format!("must be a finite number in {lo:e} … {hi:e}, got {v}")))
        }
    };
    let nonneg = |key: &str, v: f64| -> Result<f64, InputError> {
        if v.is_finite() && (0.0..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(err(key, format!("must be a finite number in 0 … {hi:e}, got {v}")))
        }
    };
    let opt_pos = |key: &str, v: Option<f64>| -> Result<Option<f64>, InputError> { v.map(|x| pos(key, x)).transpose() };
    let c = &raw.catalogue;
    let catalogue = CatalogueCoupling {
        static_stiffness: pos("catalogue.static_stiffness", c.static_stiffness)?,
        characteristic_frequency: pos("catalogue.characteristic_frequency", c.characteristic_frequency)?,
        nominal_torque: pos("catalogue.nominal_torque", c.nominal_torque)?,
        inner_inertia: nonneg("catalogue.inner_inertia", c.inner_inertia)?,
        outer_inertia: nonneg("catalogue.outer_inertia", c.outer_inertia)?,
    };
    let clearance = pos("catalogue.radial_clearance", c.radial_clearance)?;
    let width = pos("catalogue.spring_width", c.spring_width)?;
    let extras = [
        opt_pos("catalogue.outer_diameter", c.outer_diameter)?,
        opt_pos("catalogue.coupling_width", c.coupling_width)?,
        opt_pos("catalogue.damping_torque_per_pressure", c.damping_torque_per_pressure)?,
        opt_pos("catalogue.nominal_twist", c.nominal_twist)?,
    ];
    let g = &raw.geometry;
    if g.cells == 0 {
        return Err(err("geometry.cells", "must be ≥ 1, got 0".into()));
    }
    let r1 = pos("geometry.inner_radius", g.inner_radius)?;
    let r2 = pos("geometry.outer_radius", g.outer_radius)?;
    if r2 <= r1 {
        return Err(err("geometry.outer_radius", format!("must exceed inner_radius = {r1}, got {r2}")));
    }
    if let Some(d) = extras[0]
        && 2.0 * r2 > d
    {
        return Err(err("geometry.outer_radius", format!("2·r2 = {} exceeds the outer diameter {d}", 2.0 * r2)));
    }
    let h1 = pos("geometry.spring_height_inner", g.spring_height_inner)?;
    let h2 = pos("geometry.spring_height_outer", g.spring_height_outer)?;
    let key_h = if g.spring_height.is_some() { "geometry.spring_height" } else { "geometry.spring_height_inner" };
    let h = check_spring_height(source, key_h, g.spring_height.unwrap_or(0.5 * (h1 + h2)), r1, r2, g.cells)?;
    let pitch = 2.0 * std::f64::consts::PI * r1 / g.cells as f64;
    let lim = [
        pos("geometry.limiter_gap", g.limiter_gap)?,
        pos("geometry.limiter_length", g.limiter_length)?,
        pos("geometry.limiter_height", g.limiter_height)?,
        nonneg("geometry.limiter_offset", g.limiter_offset)?,
    ];
    if lim[3] >= r2 - r1 {
        return Err(err(
            "geometry.limiter_offset",
            format!("must be smaller than r2 − r1 = {}, got {}", r2 - r1, lim[3]),
        ));
    }
    let max_twist = pos("geometry.max_twist", g.max_twist)?;
    let wall_area = match g.wall_area {
        Some(v) => nonneg("geometry.wall_area", v)?,
        None => 0.0,
    };
    let wall_radius = match g.wall_radius {
        Some(v) => pos("geometry.wall_radius", v)?,
        None => r1 + 0.5 * (r2 - r1),
    };
    let s = &raw.spring;
    let e = pos("spring.youngs_modulus", s.youngs_modulus)?;
    let rho_s = pos("spring.density", s.density)?;
    let xi = nonneg("spring.modal_damping_ratio", s.modal_damping_ratio)?;
    if s.modes > 50 {
        return Err(err("spring.modes", format!("must be ≤ 50, got {}", s.modes)));
    }
    if s.load_points == 0 || s.load_points > 200 {
        return Err(err("spring.load_points", format!("must be 1 … 200, got {}", s.load_points)));
    }
    let o = &raw.oil;
    let oil = Oil {
        density: pos("oil.density", o.density)?,
        kinematic_viscosity: pos("oil.kinematic_viscosity", o.kinematic_viscosity)?,
        bulk_modulus: pos("oil.bulk_modulus", o.bulk_modulus)?,
        air_fraction: nonneg("oil.air_fraction", o.air_fraction)?,
        nucleus_fraction: nonneg("oil.nucleus_fraction", o.nucleus_fraction)?,
        vapour_pressure: pos("oil.vapour_pressure", o.vapour_pressure)?,
        mean_pressure: pos("oil.mean_pressure", o.mean_pressure)?,
    };
    if oil.air_fraction >= 0.5 {
        return Err(err("oil.air_fraction", format!("must be < 0.5, got {}", oil.air_fraction)));
    }
    if oil.mean_pressure <= oil.vapour_pressure {
        return Err(err(
            "oil.mean_pressure",
            format!("must exceed the vapour pressure {} Pa, got {}", oil.vapour_pressure, oil.mean_pressure),
        ));
    }
    let sl = &raw.slit;
    let slit_area = clearance * width;
    let (cd, orifice_area) = match (sl.discharge_coefficient, sl.effective_area) {
        (Some(cd), None) => {
            if !(cd.is_finite() && (0.0..=1.0).contains(&cd)) {
                return Err(err(
                    "slit.discharge_coefficient",
                    format!(
                        "must lie in 0 … 1 (a discharge coefficient above 1 is not physical; 0 closes the slit), got {cd}"
                    ),
                ));
            }
            (cd, cd * slit_area)
        }
        (None, Some(a)) => {
            // the flow path cannot be wider than the spring's whole face
            let limit = (r2 - r1) * width;
            if !(a.is_finite() && a >= 0.0 && a <= limit) {
                return Err(err(
                    "slit.effective_area",
                    format!("must lie in 0 … (r2 − r1)·w = {limit:.4e} m² (0 closes the slit), got {a}"),
                ));
            }
            (a / slit_area, a)
        }
        (Some(_), Some(_)) => {
            return Err(err(
                "slit.effective_area",
                "give slit.discharge_coefficient or slit.effective_area (C_d·A), not both".into(),
            ));
        }
        (None, None) => {
            return Err(err(
                "slit.discharge_coefficient",
                "missing: give slit.discharge_coefficient (C_d) or slit.effective_area (C_d·A)".into(),
            ));
        }
    };
    let slit_length = match sl.length {
        Some(v) => pos("slit.length", v)?,
        None => h,
    };
    let fit_pressure = pos("slit.fit_pressure", sl.fit_pressure)?;
    let lm = &raw.limiter;
    let fraction = pos("limiter.stiffness_fraction", lm.stiffness_fraction)?;
    let damping_per = nonneg("limiter.damping_per_stiffness", lm.damping_per_stiffness)?;
    let mut hc = HydraulicCoupling {
        name: raw.name.trim().to_string(),
        source: source.to_string(),
        catalogue,
        radial_clearance: clearance,
        spring_width: width,
        catalogue_extras: extras,
        cells: g.cells,
        inner_radius: r1,
        outer_radius: r2,
        spring_height: h,
        spring_height_calibrated: false,
        spring_heights_measured: [h1, h2],
        limiter_geometry: lim,
        max_twist,
        wall_area,
        wall_radius,
        youngs_modulus: e,
        spring_density: rho_s,
        modal_damping_ratio: xi,
        modes: s.modes,
        load_points: s.load_points,
        connection: None,
        oil,
        slit_law: sl.law,
        discharge_coefficient: cd,
        orifice_area,
        slit_length,
        fit_pressure,
        limiter_fraction: fraction,
        limiter_damping_per_stiffness: damping_per,
        checked: Checked,
    };
    if hc.chamber_volume() <= 0.0 {
        return Err(err(
            "geometry.limiter_height",
            format!("the chamber volume V0 (eq A.8) is {} m³, not positive", hc.chamber_volume()),
        ));
    }
    if g.calibrate_spring_height && g.spring_height.is_some() {
        return Err(err(
            "geometry.calibrate_spring_height",
            "cannot be used together with geometry.spring_height".into(),
        ));
    }
    if s.connection == ConnectionKind::Stiff {
        let n = hc.cells as f64;
        let kb = hc.limiter_stiffness();
        hc.connection = Some([
            opt_pos("spring.tip_stiffness", s.tip_stiffness)?.unwrap_or(kb / (n * r1 * r1)),
            opt_pos("spring.clamp_stiffness", s.clamp_stiffness)?.unwrap_or(kb / (n * r2 * r2)),
            opt_pos("spring.clamp_rotation_stiffness", s.clamp_rotation_stiffness)?.unwrap_or(kb / n),
        ]);
    } else if s.tip_stiffness.is_some() || s.clamp_stiffness.is_some() || s.clamp_rotation_stiffness.is_some() {
        return Err(err(
            "spring.connection",
            "connection stiffnesses are given but connection is not \"stiff\"".into(),
        ));
    }
    if g.calibrate_spring_height {
        let target = hc.catalogue.static_stiffness;
        let h = super::statics::height_for_static_stiffness(&hc, target);
        if h >= pitch || h >= r2 - r1 {
            return Err(err(
                "geometry.calibrate_spring_height",
                format!(
                    "the height giving C_Tstat = {target} N·m/rad is {h:.6} m, which does not fit the cell (pitch {pitch:.6} m)"
                ),
            ));
        }
        hc = hc.with_spring_height(h);
        hc.spring_height_calibrated = true;
    }
    Ok(hc)
}
