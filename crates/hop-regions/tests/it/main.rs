//! Integration tests of the policy regions.

mod boundary;
mod common;
mod generation;
mod geometry;
mod soundness;
mod tightness;
