//! Integration tests of the policy regions.

mod common;
mod generation;
mod geometry;
mod soundness;
mod tightness;
