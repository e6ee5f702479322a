//! Integration tests of the simulator: numerical flight against closed forms, event location
//! against the terrain's exact queries, wind, seeded reproducibility and run outcomes.

mod common;
mod contacts;
mod flight;
mod outcomes;
mod reproducibility;
mod sensing;
mod slip;
mod wind;
