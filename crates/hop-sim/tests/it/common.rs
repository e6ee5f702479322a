//! Shared helpers of the integration tests.

use hop_dynamics::{Apex, Control, Params, Real, Vector2};
use hop_sim::{Disturbances, ReplayController, Run, SimConfig, Tolerance, simulate};
use hop_terrain::{PieceSpec, Terrain};

/// The default hopper: 1 kg, g = 9.81, l0 = 0.4.
pub fn params() -> Params {
    Params::default()
}

/// A ground piece `[start, end]` at `height`.
pub fn ground(start: Real, end: Real, height: Real) -> PieceSpec {
    PieceSpec::ground(start, end, height)
}

/// A hole `[start, end]` with its floor at `height`.
pub fn hole(start: Real, end: Real, height: Real) -> PieceSpec {
    PieceSpec::hole(start, end, height)
}

/// A validated terrain from `specs`.
pub fn terrain(specs: &[PieceSpec]) -> Terrain {
    Terrain::new(specs).unwrap()
}

/// A goal no run reaches, so that runs end by hop limit, crash or missing policy.
pub fn unreachable_goal() -> Apex {
    Apex::new(1.0e6, 1.0e6, 0.0)
}

/// Config with an unreachable goal, `max_hops` and step `h`.
pub fn config(max_hops: usize, time_step: Real) -> SimConfig {
    SimConfig {
        goal: unreachable_goal(),
        tolerance: Tolerance::default(),
        max_hops,
        time_step,
    }
}

/// Runs `controls` open loop from `start` without disturbances, at most `controls.len()` hops.
pub fn replay(
    params: &Params,
    ground: &Terrain,
    start: Apex,
    controls: &[Control],
    time_step: Real,
) -> Run {
    let mut controller = ReplayController::new(controls.to_vec());
    simulate(
        params,
        ground,
        start,
        &mut controller,
        &Disturbances::default(),
        &config(controls.len(), time_step),
    )
}

/// `|a - b| <= tol` for vectors, with a message.
#[track_caller]
pub fn assert_vec_close(a: Vector2, b: Vector2, tol: Real, what: &str) {
    assert!(
        (a - b).abs().max_element() <= tol,
        "{what}: {a} vs {b} (tol {tol})"
    );
}

/// `|a - b| <= tol` for scalars, with a message.
#[track_caller]
pub fn assert_close(a: Real, b: Real, tol: Real, what: &str) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs {b} (diff {}, tol {tol})",
        (a - b).abs()
    );
}

/// `|a - b| <= tol` coordinate-wise for apex states.
#[track_caller]
pub fn assert_apex_close(a: &Apex, b: &Apex, tol: Real, what: &str) {
    assert!(
        a.max_abs_diff(b) <= tol,
        "{what}: {a:?} vs {b:?} (tol {tol})"
    );
}
