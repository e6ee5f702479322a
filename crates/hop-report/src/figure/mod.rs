//! SVG figures drawn with plotters: run figures (the paper's Figs. 7-9), coverage figures
//! (Figs. 4-6), sweeps, and the SLIP deadbeat's residuals and slice scans. See
//! `docs/figures.md`.

mod common;
mod coverage;
mod residual;
mod run;
mod scan;
mod sweep;

pub use coverage::{
    COVERAGE_COLUMNS, COVERAGE_ROWS, Coverage, MAX_SPEEDS, SliceCoverage, coverage_figures,
};
pub use residual::residual_figure;
pub use run::{
    CrossSection, RunFigure, Trajectory, cross_sections_for_run, recovery_apexes, run_figure,
    run_figure_with_legs, slip_legs,
};
pub use scan::{SliceReach, scan_figure};
pub use sweep::{SweepFigure, SweepSeries, sweep_figure};
