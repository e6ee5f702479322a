//! Integration tests of `hop-terrain`: construction, heights at edges, exact free-space queries on
//! hand-made terrains and against brute-force sampling on random terrains.

mod arcs;
mod brute;
mod common;
mod construction;
mod generated;
mod height;
mod segment;
