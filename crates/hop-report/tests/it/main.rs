//! Integration tests of hop-report (one binary).

mod common;
mod figures;
mod raster;
mod slip;
mod table;
mod trace;
