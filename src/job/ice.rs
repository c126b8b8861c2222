//! `torvib ice`: the transient run of one ice case with its linear comparison, and the runs behind the thesis
//! figures that `ice --out` writes.

use crate::error::Error;
use crate::model::Model;
use crate::transient::linearised::{self, LinearComparison};
use crate::transient::{COUPLING_REF_DAMPING_FREQUENCY, CouplingChoice, TransientOptions, TransientResult, run};

/// One ice case: the nonlinear run and, when asked for, the linear answers beside it.
pub struct IceAnalysis {
    /// The nonlinear run.
    pub run: TransientResult,
    /// Linear (time and frequency domain) versus nonlinear; `None` when not asked for.
    pub comparison: Option<LinearComparison>,
}

/// Run the ice case of `opts` on `model` and, with `linear`, its linear comparison. The progress bar of `opts`
/// (if any) is taken and cleared when the nonlinear run ends, before the linear one begins.
pub fn analyse(model: &Model, opts: &mut TransientOptions, linear: bool) -> Result<IceAnalysis, Error> {
    let r = run(model, opts);
    if let Some(bar) = opts.progress.take() {
        bar.finish_and_clear();
    }
    let r = r?;
    let comparison = if linear {
        let lin = linearised::linearise(model, opts, &r)?;
        Some(linearised::compare(&lin, &r, opts.after_ice, opts.output_step)?)
    } else {
        None
    };
    Ok(IceAnalysis { run: r, comparison })
}

/// The cell counts of the thesis figures: 12 cells (thesis figs 5.4–5.10) and 36 cells (figs 5.11–5.18).
pub const FIGURE_CELLS: [usize; 2] = [12, 36];

/// The runs behind the thesis figures at one cell count: the hydraulic model (coupling-M) and the classic linear
/// coupling (coupling-ref) through the same ice case.
pub struct FigureRuns {
    /// Cells of the coupling.
    pub cells: usize,
    /// The model with the coupling at this cell count.
    pub model: Model,
    /// The run with the hydraulic coupling (coupling-M).
    pub hydraulic: TransientResult,
    /// The run with the classic linear coupling, damping at [`COUPLING_REF_DAMPING_FREQUENCY`] (coupling-ref).
    pub linear: TransientResult,
}

/// The runs of the thesis figures for each of [`FIGURE_CELLS`], with the options `opts` of the run `r` (reused
/// as the hydraulic run where it already is one at that cell count).
pub fn figure_runs(model: &Model, r: &TransientResult, opts: &TransientOptions) -> Result<Vec<FigureRuns>, Error> {
    let cells_now = model.physical_coupling().map_or(36, |(_, h)| h.cells());
    let mut out = Vec::with_capacity(FIGURE_CELLS.len());
    for cells in FIGURE_CELLS {
        let m = model.with_cells(cells);
        let hydraulic = if cells == cells_now && matches!(opts.coupling, CouplingChoice::Hydraulic) {
            r.clone()
        } else {
            run(&m, &TransientOptions { coupling: CouplingChoice::Hydraulic, ..opts.clone() })?
        };
        let coupling = CouplingChoice::Linear { reference_frequency: COUPLING_REF_DAMPING_FREQUENCY };
        let linear = run(&m, &TransientOptions { coupling, ..opts.clone() })?;
        out.push(FigureRuns { cells, model: m, hydraulic, linear });
    }
    Ok(out)
}
