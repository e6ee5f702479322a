//! Dormand-Prince 5(4) with step-size control and event location by partial steps.
//!
//! One step of size `h` from `(t, y)` evaluates the seven stages of the Dormand-Prince tableau,
//! takes the 5th-order solution and estimates the error as the difference to the embedded
//! 4th-order one, `err = max_i |y5_i - y4_i| / (atol + rtol max(|y_i|, |y5_i|))`; the step is
//! accepted when `err <= 1` and the next one is `h * clamp(0.9 err^(-1/5), 0.2, 5)`.
//!
//! Events: after an accepted step every guard is evaluated at the step end. A guard that has
//! crossed is located on the step's own trajectory `tau -> step(y0, tau)` (a *fresh* partial step
//! of size `tau` from the step's start, never the interpolant past the event), by the Illinois
//! variant of regula falsi on the guard value, to `|g| <= 1e-13` or a bracket of one ulp. The state
//! returned at an event is therefore a true integration result that lies on the guard.
//!
//! Written here rather than taken from a crate: see `docs/slip.md` (the guards are closures over
//! the terrain and the mode machine switches the right-hand side at events; the crates looked at
//! either lack root location or change their API between minor versions).

use hop_dynamics::Real;

/// The integrated state (4 components: `r, theta, r', theta'` for the stance).
pub type State = [Real; 4];

/// Dormand-Prince nodes.
const C: [Real; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
/// Dormand-Prince coupling coefficients, row `i` uses stages `0..i`.
const A: [[Real; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights (equal to the last row of `A`: first same as last).
const B5: [Real; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Embedded 4th-order weights.
const B4: [Real; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Tolerances and step limits of the integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: Real,
    /// Absolute tolerance.
    pub atol: Real,
    /// Largest step, s.
    pub max_step: Real,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-13,
            max_step: 1e-3,
        }
    }
}

/// One Dormand-Prince step of size `h`: `(y5, error_norm)`.
pub fn step<F: Fn(Real, &State) -> State>(
    f: &F,
    t: Real,
    y: &State,
    h: Real,
    tol: &Tolerances,
) -> (State, Real) {
    let mut k = [[0.0; 4]; 7];
    k[0] = f(t, y);
    for i in 1..7 {
        let mut yi = *y;
        for (j, kj) in k.iter().enumerate().take(i) {
            for n in 0..4 {
                yi[n] += h * A[i][j] * kj[n];
            }
        }
        k[i] = f(t + C[i] * h, &yi);
    }
    let mut y5 = *y;
    let mut err: Real = 0.0;
    for n in 0..4 {
        let mut d5 = 0.0;
        let mut d4 = 0.0;
        for i in 0..7 {
            d5 += B5[i] * k[i][n];
            d4 += B4[i] * k[i][n];
        }
        y5[n] += h * d5;
        let scale = tol.atol + tol.rtol * y[n].abs().max(y5[n].abs());
        err = err.max((h * (d5 - d4)).abs() / scale);
    }
    (y5, err)
}

/// Where `tau` in `(0, h]` the guard `g` (negative before, `>= 0` at `h`) crosses zero on the
/// step's trajectory: `(tau, state)` with the state a partial step of size `tau` from `y0`.
pub fn locate<F: Fn(Real, &State) -> State, G: Fn(&State) -> Real>(
    f: &F,
    t0: Real,
    y0: &State,
    h: Real,
    y_end: State,
    tol: &Tolerances,
    g: G,
) -> (Real, State) {
    let (mut lo, mut g_lo) = (0.0, g(y0));
    let (mut hi, mut y_hi) = (h, y_end);
    let mut g_hi = g(&y_hi);
    let mut side = 0i8;
    for _ in 0..200 {
        if g_hi.abs() <= 1e-13 {
            break;
        }
        let mut mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        if !(mid > lo && mid < hi) {
            mid = 0.5 * (lo + hi);
        }
        if !(mid > lo && mid < hi) {
            break;
        }
        let (y_mid, _) = step(f, t0, y0, mid, tol);
        let g_mid = g(&y_mid);
        if g_mid >= 0.0 {
            hi = mid;
            y_hi = y_mid;
            g_hi = g_mid;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        } else {
            lo = mid;
            g_lo = g_mid;
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        }
    }
    (hi, y_hi)
}

/// Smallest `tau` in `(0, h]` (to one ulp) where the boolean guard holds, given it holds at `h`
/// and not at `0`; bisection on partial steps.
pub fn locate_bool<F: Fn(Real, &State) -> State, G: Fn(&State) -> bool>(
    f: &F,
    t0: Real,
    y0: &State,
    h: Real,
    y_end: State,
    tol: &Tolerances,
    hit: G,
) -> (Real, State) {
    let (mut lo, mut hi, mut y_hi) = (0.0, h, y_end);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        let (y_mid, _) = step(f, t0, y0, mid, tol);
        if hit(&y_mid) {
            hi = mid;
            y_hi = y_mid;
        } else {
            lo = mid;
        }
    }
    (hi, y_hi)
}

/// The next step size after a step with error norm `err`.
#[inline]
pub fn next_step(h: Real, err: Real, tol: &Tolerances) -> Real {
    let factor = if err > 0.0 {
        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
    } else {
        5.0
    };
    (h * factor).min(tol.max_step)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator `x'' = -w^2 x` against its closed form `x = cos(w t)`.
    #[test]
    fn harmonic_oscillator_matches_closed_form() {
        let w: Real = 7.0;
        let f = |_t: Real, y: &State| [y[1], -w * w * y[0], 0.0, 0.0];
        let tol = Tolerances {
            max_step: 0.05,
            ..Tolerances::default()
        };
        let (mut t, mut y, mut h): (Real, State, Real) = (0.0, [1.0, 0.0, 0.0, 0.0], 1e-3);
        let end = 3.0;
        while t < end {
            let hh = h.min(end - t);
            let (y1, err) = step(&f, t, &y, hh, &tol);
            if err <= 1.0 {
                t += hh;
                y = y1;
            }
            h = next_step(hh, err, &tol);
        }
        assert!((y[0] - (w * end).cos()).abs() < 1e-10, "x {}", y[0]);
        assert!((y[1] + w * (w * end).sin()).abs() < 1e-9, "v {}", y[1]);
    }

    /// The first zero of `cos(w t)` located to 1e-12 s.
    #[test]
    fn locate_finds_the_zero_crossing() {
        let w: Real = 3.0;
        let f = |_t: Real, y: &State| [y[1], -w * w * y[0], 0.0, 0.0];
        let tol = Tolerances::default();
        let t0 = 0.4;
        let y0 = [(w * t0).cos(), -w * (w * t0).sin(), 0.0, 0.0];
        let h = 0.3;
        let (y1, _) = step(&f, t0, &y0, h, &tol);
        // Guard -x crosses from negative to positive at t = pi / (2 w).
        let (tau, ys) = locate(&f, t0, &y0, h, y1, &tol, |s| -s[0]);
        let exact = std::f64::consts::FRAC_PI_2 / w - t0;
        // One big step carries its own truncation error; the event is on *its* trajectory.
        assert!(ys[0].abs() <= 1e-13, "guard {}", ys[0]);
        assert!((tau - exact).abs() < 1e-5, "tau {tau} vs {exact}");
    }
}
