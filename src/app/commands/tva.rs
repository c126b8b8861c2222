//! `torvib tva`: the torsional vibration calculation ([`crate::job::tva`]) on the command line.

use super::{Outcome, assemble, finish_check, header, load};
use crate::app::OutputArgs;
use crate::app::output::Staged;
use crate::error::Error;
use crate::job::tva::{TvaSettings, run};
use crate::linear::tva::TorqueMeasure;
use crate::report::plot;
use crate::report::tva as rv;
use std::path::PathBuf;

/// Run the calculation and print its tables; exit status 1 on a FAIL.
pub(super) fn tva(
    path: Option<PathBuf>,
    from_rpm: Option<f64>,
    to_rpm: Option<f64>,
    steps: usize,
    sum_of_amplitudes: bool,
    out: &OutputArgs,
) -> Result<Outcome, Error> {
    let model = std::sync::Arc::new(load(&path)?);
    let asm = assemble(&model);
    let measure = if sum_of_amplitudes { TorqueMeasure::SumOfAmplitudes } else { TorqueMeasure::HalfRange };
    let r = run(&asm, &TvaSettings { from_rpm, to_rpm, steps, measure })?;
    let mut text = header(&model);
    for line in rv::summary_text(&model, &r) {
        text += &line;
        text += "\n";
    }
    text += "\n";
    let tables = [rv::stress_table(&r), rv::barred_table(&r), rv::coupling_table(&r), rv::hammer_table(&r)];
    for t in tables.iter().filter(|t| !t.is_empty()) {
        text += &t.render();
        text += "\n";
    }
    let phase = rv::phase_table(&model, &r, true);
    if !phase.is_empty() {
        text += &phase.render();
    }
    let csv = rv::speed_table(&r);
    let draw = || -> plot::PlotResult {
        let mut svgs = rv::stress_svgs(&r)?;
        svgs.extend(rv::phase_svgs(&r)?);
        Ok(plot::stack(&svgs))
    };
    let exit = if r.pass { 0 } else { 1 };
    let done = format!("verdict {}", rv::verdict_word(r.pass));
    finish_check(out, text, rv::tva_json(&model, &r), Some(&csv), Some(&draw), exit, Some(done), Staged::default())
}
