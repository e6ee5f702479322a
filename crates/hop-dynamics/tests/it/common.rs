//! Independent reference computations: a numerical ballistic integrator with event location and a
//! bounce written as a tangential/normal decomposition. None of it calls the crate's formulas.

use hop_dynamics::{Params, Real, Vector2};

/// A full flight state `(y, z, vy, vz)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    pub y: Real,
    pub z: Real,
    pub vy: Real,
    pub vz: Real,
}

/// Gravity-only dynamics `(y, z, vy, vz)' = (vy, vz, 0, -g)`.
fn deriv(s: &State, g: Real) -> State {
    State {
        y: s.vy,
        z: s.vz,
        vy: 0.0,
        vz: -g,
    }
}

fn axpy(s: &State, h: Real, d: &State) -> State {
    State {
        y: s.y + h * d.y,
        z: s.z + h * d.z,
        vy: s.vy + h * d.vy,
        vz: s.vz + h * d.vz,
    }
}

/// One classical Runge-Kutta step of size `h`.
pub fn rk4(s: &State, h: Real, g: Real) -> State {
    let k1 = deriv(s, g);
    let k2 = deriv(&axpy(s, 0.5 * h, &k1), g);
    let k3 = deriv(&axpy(s, 0.5 * h, &k2), g);
    let k4 = deriv(&axpy(s, h, &k3), g);
    State {
        y: s.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
        z: s.z + h / 6.0 * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z),
        vy: s.vy + h / 6.0 * (k1.vy + 2.0 * k2.vy + 2.0 * k3.vy + k4.vy),
        vz: s.vz + h / 6.0 * (k1.vz + 2.0 * k2.vz + 2.0 * k3.vz + k4.vz),
    }
}

const STEP: Real = 1e-2;

/// Integrates from `s` until the event function `f` changes sign from `>= 0` to `< 0`; locates the
/// event by bisection on the last step. Returns the elapsed time and the state at the event.
fn integrate_until(s: State, g: Real, f: impl Fn(&State) -> Real) -> (Real, State) {
    assert!(f(&s) >= 0.0, "event already passed at the start");
    let mut t = 0.0;
    let mut cur = s;
    for _ in 0..1_000_000 {
        let next = rk4(&cur, STEP, g);
        if f(&next) < 0.0 {
            let (mut lo, mut hi) = (0.0, STEP);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if f(&rk4(&cur, mid, g)) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return (t + lo, rk4(&cur, lo, g));
        }
        t += STEP;
        cur = next;
    }
    panic!("no event within the integration horizon");
}

/// Simulated fall from the apex `(y, z, yd)` to the height `z_v`: `(time, touchdown state)`.
pub fn sim_fall(y: Real, z: Real, yd: Real, z_v: Real, g: Real) -> (Real, State) {
    let start = State {
        y,
        z,
        vy: yd,
        vz: 0.0,
    };
    if z == z_v {
        return (0.0, start);
    }
    integrate_until(start, g, |s| s.z - z_v)
}

/// Simulated rise from `(y, z)` with velocity `(vy, vz)`, `vz > 0`, to the apex: `(time, apex)`.
pub fn sim_rise(y: Real, z: Real, vy: Real, vz: Real, g: Real) -> (Real, State) {
    integrate_until(State { y, z, vy, vz }, g, |s| s.vz)
}

/// The bounce written independently of the crate: split `v` along the surface tangent
/// `t = (cos th, sin th)` and normal `n = (-sin th, cos th)`, keep the tangential part and
/// multiply the normal part by `-k`.
pub fn bounce(v: Vector2, k: Real, theta: Real) -> Vector2 {
    let t = Vector2::new(theta.cos(), theta.sin());
    let n = Vector2::new(-theta.sin(), theta.cos());
    let vt = v.x * t.x + v.y * t.y;
    let vn = v.x * n.x + v.y * n.y;
    Vector2::new(vt * t.x - k * vn * n.x, vt * t.y - k * vn * n.y)
}

/// The whole hop, simulated: fall onto `z_v`, bounce, shift by `dy`, rise to the next apex.
/// `None` when the liftoff velocity does not point up.
pub fn sim_hop(
    apex: (Real, Real, Real),
    z_v: Real,
    g: Real,
    u: (Real, Real, Real),
) -> Option<(Real, Real, Real)> {
    let ((y, z, yd), (k, theta, dy)) = (apex, u);
    let (_, td) = sim_fall(y, z, yd, z_v, g);
    let vp = bounce(Vector2::new(td.vy, td.vz), k, theta);
    if vp.y.is_nan() || vp.y <= 0.0 {
        return None;
    }
    let (_, apex) = sim_rise(td.y + dy, z_v, vp.x, vp.y, g);
    Some((apex.y, apex.z, apex.vy))
}

/// Parameters with the given gravity (mass 1, leg 0.4).
pub fn params_g(g: Real) -> Params {
    Params::new(1.0, g, 0.4).expect("valid parameters")
}

/// `|a - b| <= tol`, with a readable message.
#[track_caller]
pub fn assert_close(a: Real, b: Real, tol: Real, what: &str) {
    assert!(
        (a - b).abs() <= tol,
        "{what}: {a} vs {b} (diff {:e}, tol {tol:e})",
        (a - b).abs()
    );
}
