//! Integration tests of `hop-dynamics`: every closed form of the model notes
//! (`../shared/design/model.md`) against independent computations (a numerical integrator, a
//! tangential/normal bounce, bisection), and the paper's errata. Index: `docs/model-checks.md`.

mod common;
mod deadbeat;
mod domain;
mod energy;
mod feasible;
mod flight;
mod params;
mod stance;
