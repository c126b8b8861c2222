//! Tables and JSON documents for the linear analyses. Field names follow the command-line contract of
//! DESIGN.md; extra fields are added, none renamed.

use super::table::{Table, num};
use crate::assembly::Assembly;
use crate::linear::{Campbell, DampedMode, ForcedResponse, Margin, Modes, TransferFunction, UndampedMode};
use crate::model::rad_s_to_rpm;
use faer::c64;
use serde::Serialize;
use serde::ser::{SerializeStruct, Serializer};
use serde_json::{Value, json};

/// Undamped and damped mode tables.
pub fn modes_tables(asm: &Assembly, m: &Modes) -> (Table, Table) {
    let mut u = Table::new(
        format!("Undamped modes at {} rpm (residual ‖Kx − ω²Mx‖/(‖K‖‖x‖))", num(rad_s_to_rpm(m.speed), 5)),
        &["mode", "frequency [Hz]", "ω [rad/s]", "rigid", "residual [-]", "largest angles"],
    );
    for (i, mode) in m.undamped.iter().enumerate() {
        u.row(vec![
            format!("{}", i + 1),
            num(mode.frequency_hz(), 6),
            num(mode.omega, 6),
            if mode.rigid { "yes".into() } else { "".into() },
            format!("{:.1e}", mode.residual),
            shape_summary(asm, &mode.shape),
        ]);
    }
    let mut d = Table::new(
        "Damped modes (one per conjugate pair; residual ‖Q(λ)x‖/(‖K‖‖x‖))",
        &["mode", "frequency [Hz]", "Re λ [1/s]", "Im λ [rad/s]", "damping ratio [-]", "residual [-]"],
    );
    for (i, mode) in m.damped.iter().enumerate() {
        d.row(vec![
            format!("{}", i + 1),
            num(mode.frequency_hz(), 6),
            num(mode.eigenvalue.re, 5),
            num(mode.eigenvalue.im, 6),
            num(mode.damping_ratio(), 4),
            format!("{:.1e}", mode.residual),
        ]);
    }
    (u, d)
}

/// The three nodes with the largest angles, e.g. "flange +1.000, engine -0.030, propeller -4.6e-4".
///
/// Ordered by the size as printed (four significant digits), ties in model order: the equal angles of a
/// rigid-body mode always list the same way, whatever the last bits of the eigenvector.
fn shape_summary(asm: &Assembly, shape: &[f64]) -> String {
    let printed = |v: f64| crate::model::round_significant(v.abs(), 4);
    // the three largest printed magnitudes, the lower index first among equals (what a stable sort gives), in
    // one pass: a sort of 100 000 DOFs per mode cost more than the mode
    let mut top: Vec<(f64, usize)> = Vec::with_capacity(4);
    for (i, &v) in shape.iter().enumerate() {
        let p = printed(v);
        if top.len() < 3 || p > top[top.len() - 1].0 {
            let at = top.iter().position(|&(q, _)| p > q).unwrap_or(top.len());
            top.insert(at, (p, i));
            top.truncate(3);
        }
    }
    top.iter()
        .map(|&(_, i)| i)
        .map(|i| format!("{} {}", asm.model.nodes[i].name, signed(shape[i])))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A relative angle with its sign, three decimals; one that would print as ±0.000 in exponent form instead, so
/// that no "-0.000" appears and a small angle keeps its size.
fn signed(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() < 5e-4 {
        format!("{v:+.1e}")
    } else {
        format!("{v:+.3}")
    }
}

#[cfg(test)]
mod tests {
    use super::signed;
    use super::{Shapes, modes_json_with};
    use crate::assembly::Assembly;
    use crate::linear::modes::{ModeOptions, modes};
    use crate::report::finite::first_non_finite;
    use faer::c64;

    /// The modes document's own check finds what the generic walk finds, at the same path: a non-finite number
    /// in an undamped shape, in a damped shape (NaN, or parts whose magnitude overflows), or outside the shapes;
    /// and a shape that the document leaves out is not reported.
    #[test]
    fn the_modes_document_check_agrees_with_the_generic_walk_on_every_kind_of_non_finite_number() {
        let asm = Assembly::new(&crate::model::reference_model());
        let clean = modes(&asm, &ModeOptions::default()).unwrap();
        for shapes in [Shapes::None, Shapes::Nodes, Shapes::All] {
            assert_eq!(modes_json_with(&asm, &clean, shapes).first_non_finite(), None);
        }
        type Spoil = fn(&mut crate::linear::modes::Modes);
        let cases: [(&str, Spoil); 6] = [
            ("undamped shape", |m| m.undamped[1].shape[2] = f64::NAN),
            ("damped shape", |m| m.damped[1].shape[2] = c64::new(0.0, f64::INFINITY)),
            ("damped magnitude", |m| m.damped[0].shape[1] = c64::new(f64::MAX, f64::MAX)),
            ("damped residual", |m| m.damped[2].residual = f64::NAN),
            ("large but finite", |m| m.damped[0].shape[1] = c64::new(f64::MAX, 0.0)),
            ("a shape before a field", |m| {
                m.undamped[0].shape[2] = f64::NAN;
                m.undamped[1].omega = f64::INFINITY;
            }),
        ];
        for (what, spoil) in cases {
            let mut m = modes(&asm, &ModeOptions::default()).unwrap();
            spoil(&mut m);
            for shapes in [Shapes::None, Shapes::Nodes, Shapes::All] {
                let doc = modes_json_with(&asm, &m, shapes);
                assert_eq!(doc.first_non_finite(), first_non_finite(&doc), "{what}, {shapes:?}");
            }
        }
        let mut m = modes(&asm, &ModeOptions::default()).unwrap();
        m.damped[1].shape[2] = c64::new(f64::NAN, 0.0);
        assert_eq!(
            modes_json_with(&asm, &m, Shapes::All).first_non_finite().as_deref(),
            Some("damped[1].shape[2].magnitude")
        );
        assert_eq!(modes_json_with(&asm, &m, Shapes::Nodes).first_non_finite(), None);
    }

    #[test]
    fn report_small_angles_print_without_negative_zero() {
        assert_eq!(signed(-4.6e-4), "-4.6e-4");
        assert_eq!(signed(4.9e-4), "+4.9e-4");
        assert_eq!(signed(-0.0306), "-0.031");
        assert_eq!(signed(1.0), "+1.000");
        assert_eq!(signed(-0.0), "0");
    }
}

/// How much of the mode shapes the `modes` document carries (`--shapes`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Shapes {
    /// No shape arrays: frequencies, damping and residuals only.
    None,
    /// The undamped modes' node angles (`shape: [{node, angle}]`); no complex shapes of the damped modes.
    Nodes,
    /// Every shape: the undamped node angles and the damped modes' complex node shapes (magnitude, phase).
    #[default]
    All,
}

/// One node of an undamped mode shape.
#[derive(Serialize)]
struct ShapeEntry<'a> {
    node: &'a str,
    angle: f64,
}

/// One node of a damped (complex) mode shape.
#[derive(Serialize)]
struct ComplexShapeEntry<'a> {
    node: &'a str,
    magnitude: f64,
    phase_deg: f64,
}

/// The node angles of an undamped mode, written entry by entry (no list is built).
struct UndampedShape<'a> {
    asm: &'a Assembly,
    shape: &'a [f64],
}

impl Serialize for UndampedShape<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.asm.model.nodes.iter().zip(self.shape).map(|(n, a)| ShapeEntry { node: &n.name, angle: *a }))
    }
}

/// The complex node shape of a damped mode, written entry by entry.
struct DampedShape<'a> {
    asm: &'a Assembly,
    shape: &'a [c64],
}

impl Serialize for DampedShape<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.asm.model.nodes.iter().zip(self.shape).map(|(n, a)| ComplexShapeEntry {
            node: &n.name,
            magnitude: a.norm(),
            phase_deg: a.arg().to_degrees(),
        }))
    }
}

/// An undamped mode in the `modes` document.
struct UndampedJson<'a> {
    asm: &'a Assembly,
    index: usize,
    mode: &'a UndampedMode,
    shapes: Shapes,
}

impl Serialize for UndampedJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let u = self.mode;
        let with_shape = self.shapes != Shapes::None;
        let mut st = s.serialize_struct("UndampedJson", 6 + usize::from(with_shape))?;
        st.serialize_field("mode", &(self.index + 1))?;
        st.serialize_field("frequency_hz", &u.frequency_hz())?;
        st.serialize_field("omega_rad_s", &u.omega)?;
        st.serialize_field("rigid", &u.rigid)?;
        if with_shape {
            st.serialize_field("shape", &UndampedShape { asm: self.asm, shape: &u.shape })?;
        }
        st.serialize_field("residual", &u.residual)?;
        st.serialize_field("self_consistent_iterations", &u.iterations)?;
        st.end()
    }
}

/// A damped mode in the `modes` document.
struct DampedJson<'a> {
    asm: &'a Assembly,
    index: usize,
    mode: &'a DampedMode,
    shapes: Shapes,
}

impl Serialize for DampedJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let d = self.mode;
        let with_shape = self.shapes == Shapes::All;
        let mut st = s.serialize_struct("DampedJson", 7 + usize::from(with_shape))?;
        st.serialize_field("mode", &(self.index + 1))?;
        st.serialize_field("eigenvalue_re", &d.eigenvalue.re)?;
        st.serialize_field("eigenvalue_im", &d.eigenvalue.im)?;
        st.serialize_field("frequency_hz", &d.frequency_hz())?;
        st.serialize_field("damping_ratio", &d.damping_ratio())?;
        st.serialize_field("residual", &d.residual)?;
        st.serialize_field("self_consistent_iterations", &d.iterations)?;
        if with_shape {
            st.serialize_field("shape", &DampedShape { asm: self.asm, shape: &d.shape })?;
        }
        st.end()
    }
}

/// The `modes` JSON document. It borrows the result and writes it field by field, so serialising it to a
/// writer holds nothing beyond the result itself (big models have long shape lists).
pub struct ModesJson<'a> {
    asm: &'a Assembly,
    m: &'a Modes,
    shapes: Shapes,
}

impl Serialize for ModesJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (asm, m, shapes) = (self.asm, self.m, self.shapes);
        let mut st = s.serialize_struct("ModesJson", 8)?;
        st.serialize_field("model", &asm.model.name)?;
        st.serialize_field("speed_rpm", &rad_s_to_rpm(m.speed))?;
        st.serialize_field("dofs", &asm.n())?;
        st.serialize_field(
            "undamped",
            &Seq(|| m.undamped.iter().enumerate().map(|(index, mode)| UndampedJson { asm, index, mode, shapes })),
        )?;
        st.serialize_field(
            "damped",
            &Seq(|| m.damped.iter().enumerate().map(|(index, mode)| DampedJson { asm, index, mode, shapes })),
        )?;
        st.serialize_field("real_eigenvalues", &m.real_eigenvalues)?;
        st.serialize_field("residual_tolerance", &m.residual_tolerance)?;
        st.serialize_field(
            "units",
            &json!({"frequency_hz": "Hz", "omega_rad_s": "rad/s", "eigenvalue": "1/s", "angle": "-"}),
        )?;
        st.end()
    }
}

/// A list serialised from an iterator made on demand.
struct Seq<F>(F);

impl<F, I> Serialize for Seq<F>
where
    F: Fn() -> I,
    I: Iterator,
    I::Item: Serialize,
{
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((self.0)())
    }
}

impl ModesJson<'_> {
    /// The first non-finite number of the document, by its path: what [`crate::report::finite::first_non_finite`]
    /// of the document gives, found faster. The fields besides the shapes are walked as usual; the shapes are
    /// checked on the numbers behind them (a finite angle is written as it is; a complex entry of finite parts has
    /// a finite phase, and a finite magnitude when neither part exceeds f64::MAX/2, else as computed); only when
    /// something is not finite does the generic walk run over the whole document, for the path in document order.
    ///
    /// Why: the generic walk computes every magnitude and phase of the document once more before it is
    /// written: 3·10⁷ of them on the 10⁶-inertia chain, as long as the writing itself.
    pub fn first_non_finite(&self) -> Option<String> {
        let bare = ModesJson { asm: self.asm, m: self.m, shapes: Shapes::None };
        let undamped_bad =
            || self.shapes != Shapes::None && self.m.undamped.iter().any(|u| u.shape.iter().any(|a| !a.is_finite()));
        let damped_bad = || {
            let half = f64::MAX / 2.0;
            let bad = |a: &c64| {
                let finite = a.re.is_finite() && a.im.is_finite();
                !finite || (a.re.abs().max(a.im.abs()) > half && !a.norm().is_finite())
            };
            self.shapes == Shapes::All && self.m.damped.iter().any(|d| d.shape.iter().any(bad))
        };
        if crate::report::finite::first_non_finite(&bare).is_some() || undamped_bad() || damped_bad() {
            return crate::report::finite::first_non_finite(self);
        }
        None
    }
}

/// The `modes` JSON document, with all the shapes (`--shapes all`).
pub fn modes_json<'a>(asm: &'a Assembly, m: &'a Modes) -> ModesJson<'a> {
    modes_json_with(asm, m, Shapes::All)
}

/// The `modes` JSON document with the shapes that `shapes` asks for.
pub fn modes_json_with<'a>(asm: &'a Assembly, m: &'a Modes, shapes: Shapes) -> ModesJson<'a> {
    ModesJson { asm, m, shapes }
}

/// Campbell table (frequencies per speed), crossings table.
pub fn campbell_tables(c: &Campbell) -> (Table, Table) {
    let mut headers: Vec<String> = vec!["speed [rpm]".into()];
    for j in 0..c.frequency_hz.len() {
        headers.push(format!("mode {} [Hz]", j + 1));
        headers.push(format!("ζ{} [-]", j + 1));
    }
    let hdr: Vec<&str> = headers.iter().map(String::as_str).collect();
    let mut t = Table::new("Campbell table: damped natural frequencies and damping ratios", &hdr);
    for (i, &s) in c.speeds.iter().enumerate() {
        let mut row = vec![speed_cell(s)];
        for j in 0..c.frequency_hz.len() {
            row.push(num(c.frequency_hz[j][i], 6));
            row.push(num(c.damping_ratio[j][i], 4));
        }
        t.row(row);
    }
    let mut x = Table::new(
        format!("Crossings (root finding, relative tolerance {:.0e})", c.crossing_tolerance),
        &["mode", "order line", "speed [rpm]", "frequency [Hz]"],
    );
    for cr in &c.crossings {
        x.row(vec![format!("{}", cr.mode), cr.label.clone(), num(cr.speed_rpm(), 7), num(cr.frequency_hz, 6)]);
    }
    // on a page, the long table shows the speeds next to the crossings (the full table behind a disclosure)
    let speeds: Vec<f64> = c.speeds.iter().map(|&s| rad_s_to_rpm(s)).collect();
    t.keep_rows(
        c.crossings.iter().flat_map(|cr| nearest_rows(&speeds, cr.speed_rpm())).collect(),
        "the speeds either side of each crossing",
    );
    (t, x)
}

/// A speed cell of the Campbell and forced-response tables: two decimals at every speed \[rpm\].
fn speed_cell(speed: f64) -> String {
    format!("{:.2}", rad_s_to_rpm(speed))
}

/// The rows of an ascending speed grid `speeds` that bracket `at` (one row when `at` is outside the grid or on a
/// grid point).
fn nearest_rows(speeds: &[f64], at: f64) -> Vec<usize> {
    let i = speeds.partition_point(|&s| s < at);
    match i {
        0 => vec![0],
        _ if i == speeds.len() => vec![i - 1],
        _ if speeds[i] == at => vec![i],
        _ => vec![i - 1, i],
    }
}

/// A speed range "60.0–150.0 rpm" at one precision for both ends (one decimal) \[rpm\] from \[rad/s\].
pub fn rpm_range(range: [f64; 2]) -> String {
    format!("{:.1}–{:.1} rpm", rad_s_to_rpm(range[0]), rad_s_to_rpm(range[1]))
}

/// The `campbell` JSON document.
pub fn campbell_json(asm: &Assembly, c: &Campbell) -> Value {
    json!({
        "model": asm.model.name,
        "speeds_rpm": c.speeds.iter().map(|&s| rad_s_to_rpm(s)).collect::<Vec<_>>(),
        "modes": (0..c.frequency_hz.len()).map(|j| json!({
            "mode": j + 1,
            "frequency_hz": c.frequency_hz[j],
            "damping_ratio": c.damping_ratio[j],
        })).collect::<Vec<_>>(),
        "orders": c.orders.iter().map(|o| json!({"order": o.order, "label": o.label, "speed_ratio": o.ratio})).collect::<Vec<_>>(),
        "crossings": c.crossings.iter().map(|x| json!({
            "mode": x.mode, "order": x.order, "label": x.label, "speed_rpm": x.speed_rpm(), "frequency_hz": x.frequency_hz
        })).collect::<Vec<_>>(),
        "crossing_tolerance": c.crossing_tolerance,
    })
}

/// Margin verdict text.
pub fn margin_text(m: &Margin) -> String {
    let (head, table, verdict) = margin_parts(m);
    let mut s = head + "\n";
    if let Some(t) = table {
        s += &t.render();
    }
    s + &verdict + "\n"
}

/// The margin's parts: the heading line, the resonances inside the widened range (none when it passes) and the
/// verdict line ("PASS: …" or "FAIL: …").
pub fn margin_parts(m: &Margin) -> (String, Option<Table>, String) {
    let head = format!(
        "Ice-class resonance margin (first blade order Z = {}): operating range {}, checked {} (±{:.0} %)",
        m.blade_order,
        rpm_range(m.operating_range),
        rpm_range(m.checked_range),
        100.0 * m.margin
    );
    if m.pass {
        (head, None, "PASS: no first blade-order torsional resonance in the widened range.".into())
    } else {
        let mut t = Table::new("", &["mode", "speed [rpm]", "frequency [Hz]"]);
        for r in &m.resonances {
            t.row(vec![format!("{}", r.mode), num(r.speed_rpm(), 7), num(r.frequency_hz, 6)]);
        }
        let verdict = format!(
            "FAIL: {} first blade-order resonance(s) in the widened range: the rules require a transient torsional \
             analysis in the time domain.",
            m.resonances.len()
        );
        (head, Some(t), verdict)
    }
}

/// The `margin` JSON document.
pub fn margin_json(m: &Margin) -> Value {
    json!({
        "blade_order": m.blade_order,
        "operating_range_rpm": [rad_s_to_rpm(m.operating_range[0]), rad_s_to_rpm(m.operating_range[1])],
        "checked_range_rpm": [rad_s_to_rpm(m.checked_range[0]), rad_s_to_rpm(m.checked_range[1])],
        "margin": m.margin,
        "resonances": m.resonances.iter().map(|x| json!({
            "mode": x.mode, "order": x.order, "speed_rpm": x.speed_rpm(), "frequency_hz": x.frequency_hz
        })).collect::<Vec<_>>(),
        "pass": m.pass,
    })
}

/// Transfer-function table.
pub fn transfer_table(tf: &TransferFunction, unit: &str) -> Table {
    let mag_header = format!("|H| [{unit}]");
    let mut t = Table::new("", &["frequency [Hz]", &mag_header, "phase [deg]"]);
    for ((f, m), p) in tf.frequency_hz.iter().zip(tf.magnitude()).zip(tf.phase_deg()) {
        t.row(vec![num(*f, 7), format!("{m:.6e}"), format!("{p:.3}")]);
    }
    t
}

/// The `response` JSON document.
pub fn transfer_json(tf: &TransferFunction, input: &str, output: &str, unit: &str, speed: f64) -> Value {
    json!({
        "input": input,
        "output": output,
        "unit": unit,
        "speed_rpm": rad_s_to_rpm(speed),
        "frequency_hz": tf.frequency_hz,
        "magnitude": tf.magnitude(),
        "phase_deg": tf.phase_deg(),
    })
}

/// Forced-response table (total vibratory torque per element and speed).
pub fn forced_table(fr: &ForcedResponse) -> Table {
    let mut headers = vec!["speed [rpm]".to_string()];
    headers.extend(fr.names.iter().map(|n| format!("{n} [kN·m]")));
    let hdr: Vec<&str> = headers.iter().map(String::as_str).collect();
    let mut t = Table::new(
        format!(
            "Vibratory torque amplitude, sum over harmonics {} (per speed-node revolution)",
            fr.harmonics
                .iter()
                .map(|h| super::table::short(crate::model::round_significant(*h, 6)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        &hdr,
    );
    let totals: Vec<Vec<f64>> = (0..fr.names.len()).map(|i| fr.total(i)).collect();
    for (s, &speed) in fr.speeds.iter().enumerate() {
        let mut row = vec![speed_cell(speed)];
        row.extend(totals.iter().map(|t| num(t[s] / 1e3, 5)));
        t.row(row);
    }
    // on a page, the long table shows its peaks: every local maximum of an element's torque, and both ends
    let n = fr.speeds.len();
    let mut keys = vec![0, n.saturating_sub(1)];
    for tot in &totals {
        keys.extend((1..n.saturating_sub(1)).filter(|&i| tot[i] >= tot[i - 1] && tot[i] > tot[i + 1]));
    }
    t.keep_rows(keys, "the peaks of each element's torque and the ends of the range");
    t
}

/// The `forced` JSON document.
pub fn forced_json(fr: &ForcedResponse) -> Value {
    json!({
        "speeds_rpm": fr.speeds.iter().map(|&s| rad_s_to_rpm(s)).collect::<Vec<_>>(),
        "harmonics": fr.harmonics,
        "elements": fr.names.iter().enumerate().map(|(i, n)| json!({
            "name": n,
            "amplitude_by_harmonic": fr.amplitude[i],
            "total": fr.total(i),
        })).collect::<Vec<_>>(),
        "units": {"amplitude": "N·m"},
    })
}
