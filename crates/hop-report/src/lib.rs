//! Reports of the hopper planner: policy tables, a versioned JSON trace of runs, and SVG figures
//! in the style of Arslan, Saranli and Morgul's Figs. 4-9.
//!
//! Everything returns `String`s (or JSON values); nothing here touches the file system: the
//! caller (the xtask) writes the files. Figures are drawn with `plotters`' SVG backend; text
//! layout uses DejaVu Sans embedded from the `dejavu` crate through plotters' pure-Rust
//! `ab_glyph` font backend, so no system font or native library is needed to *produce* a figure
//! (a viewer renders the `<text>` elements with its own `sans-serif` font).
//!
//! - [`policy_table`], [`policy_rows`], [`policy_summary`]: the policy table (JSON) and a short
//!   human summary of a generation.
//! - [`trace_json`], [`trace`]: the run trace, schema version [`TRACE_VERSION`]
//!   (documented in `docs/trace.md`).
//! - [`run_figure`], [`coverage_figures`]: the figures (documented in `docs/figures.md`).
//! - [`raster`]: the grid rasteriser behind the region drawings.
//!
//! ```
//! use hop_dynamics::Params;
//! use hop_regions::{GenerationParams, Model, generate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 2.0, 0.0)]).unwrap();
//! let generated = generate(&Model::new(Params::default(), &ground), &GenerationParams::default())
//!     .unwrap();
//! let summary = hop_report::policy_summary(&generated);
//! assert!(summary.contains("288"), "{summary}");
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod error;
pub mod figure;
pub mod raster;
mod slip;
mod table;
mod trace;

pub use error::{Error, Result};
pub use figure::{
    Coverage, CrossSection, RunFigure, SliceCoverage, SliceReach, SweepFigure, SweepSeries,
    Trajectory, coverage_figures, cross_sections_for_run, recovery_apexes, residual_figure,
    run_figure, run_figure_with_legs, scan_figure, slip_legs, sweep_figure,
};
pub use slip::{SlipHopRow, slip_hop_rows, slip_hop_rows_by, slip_hop_table, slip_hop_table_of};
pub use table::{BoxRow, PolicyRow, SectionRow, policy_rows, policy_summary, policy_table};
pub use trace::{
    InstanceInfo, TRACE_VERSION, Trace, TraceApex, TraceCrash, TraceInput, TracePolicy, TraceRun,
    TraceSlip, trace, trace_json,
};
