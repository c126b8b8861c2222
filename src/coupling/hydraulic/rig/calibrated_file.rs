//! The calibrated coupling file: the input file's text with every fitted value written in place and marked as
//! fitted, by which command, with its start value and bounds. Comments and layout of the input stay as they were.

use super::calibrate::{Calibration, Parameter};
use toml_edit::{DocumentMut, Item, value};

/// Why the calibrated coupling file cannot be made from the original's text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibratedFileError {
    /// The original is not TOML: the parser's error.
    #[error("{0}")]
    NotToml(#[from] toml_edit::TomlError),
    /// The section a fitted value belongs in is not a table.
    #[error("`{section}` is not a table")]
    NotATable {
        /// The section, e.g. `geometry`.
        section: String,
    },
}

/// The text of the calibrated coupling file.
///
/// # Input
/// `original` the text of the coupling file the calibration started from; `cal` the calibration; `command` the
/// command line that made it (written beside each fitted value).
///
/// # Output
/// The new file's text, or why it cannot be written: `original` is not TOML, or a section of a fitted value is not
/// a table (it was read by the same parser before, so neither happens for a file torvib loaded).
pub fn calibrated_file(original: &str, cal: &Calibration, command: &str) -> Result<String, CalibratedFileError> {
    let mut doc: DocumentMut = original.parse()?;
    for f in &cal.parameters {
        let key = f.bounds.parameter.key();
        let (section, name) = key.split_once('.').expect("parameter keys are section.name");
        let table = doc
            .entry(section)
            .or_insert(toml_edit::table())
            .as_table_mut()
            .ok_or_else(|| CalibratedFileError::NotATable { section: section.to_string() })?;
        match f.bounds.parameter {
            // an explicit height replaces the load-time calibration to C_Tstat
            Parameter::SpringHeight => {
                table.remove("calibrate_spring_height");
            }
            // the effective area replaces the discharge coefficient
            Parameter::OrificeArea => {
                table.remove("discharge_coefficient");
            }
            _ => {}
        }
        // six significant digits: far finer than the fit's tolerance, and readable
        let rounded: f64 = format!("{:.5e}", f.value).parse().unwrap_or(f.value);
        table[name] = value(rounded);
        if let Some(v) = table.get_mut(name).and_then(Item::as_value_mut) {
            let d = v.decor_mut();
            d.set_prefix(" ");
            d.set_suffix(format!(
                "  # [{}] FITTED by `{command}` (start {:.4e}, bounds {:.4e} … {:.4e}{})",
                f.bounds.parameter.unit(),
                f.start,
                f.bounds.lower,
                f.bounds.upper,
                if f.at_bound { ", AT A BOUND" } else { "" },
            ));
        }
    }
    let mut text = String::new();
    text.push_str(&format!(
        "# Calibrated by `{command}` (torvib {}):\n# worst |K − C_Tdyn|/C_Tdyn = {:.2} %, worst |κ − κ_cat| = {:.3} over {} frequencies {:.4} … {:.4} rad/s\n\
         # at {} % T_KN; {} rig runs. Values marked FITTED come from that fit.\n",
        env!("CARGO_PKG_VERSION"),
        100.0 * cal.worst_stiffness_error(),
        cal.worst_damping_error(),
        cal.points.len(),
        cal.points.first().map_or(0.0, |p| p.omega),
        cal.points.last().map_or(0.0, |p| p.omega),
        100.0 * cal.rig_points.first().map_or(0.0, |p| p.amplitude / cal.coupling.catalogue.nominal_torque),
        cal.rig_runs,
    ));
    text.push_str(&doc.to_string());
    Ok(text)
}
