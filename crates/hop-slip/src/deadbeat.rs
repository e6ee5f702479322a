//! The SLIP deadbeat: the controls within the limits whose next apex is a goal apex, by a
//! projected Gauss-Newton iteration on the integrated apex map, and the ball-to-SLIP
//! correspondences it starts from.
//!
//! Unknowns `x = (phi, ln K_c, ln K_d)` (log stiffness: the three are then of similar scale),
//! residual `R(x) = F_slip(X, u(x)) - X_g` over `(y, z, yd)`. Each iteration: the Jacobian by
//! forward differences; the Newton step `dx = -J^-1 R`; a variable sitting on a bound that the
//! step would push out is fixed and the rest solved in the least-squares sense,
//! `(J_F^T J_F) dx_F = -J_F^T R_F`; then a backtracking line search on `|R|^2` over the step
//! clamped into the limits. It stops when `max |R_i| <= tolerance`, when no step decreases `|R|`
//! (the best control within the limits) or after `max_iterations`.

use hop_dynamics::math::Matrix2;
use hop_dynamics::{Apex, Control, Params, Real, Vector3};

use crate::map::apex_map;
use crate::{SlipControl, SlipParams};

/// The ball-to-SLIP correspondences (the paper, Section III-A) as a starting control.
///
/// `k -> K_d / K_c = k^2` (the spring returns `K_d / K_c` of the radial energy it stored, the
/// ball `k^2` of the normal one), with `sqrt(K_c K_d) = K` (the nominal stiffness: the ball's `dy`
/// is not an independent SLIP input, see `docs/slip.md`); `theta -> phi = phi_n + theta`, the
/// offset from the neutral angle `phi_n = asin(yd T / (2 l0))` at which a stance of duration
/// `T = pi sqrt(m / K)` sweeps symmetrically under the body. Clamped into the limits.
pub fn from_ball(params: &Params, slip: &SlipParams, apex: &Apex, ball: &Control) -> SlipControl {
    let k_avg = slip.stiffness;
    let ratio = (ball.k * ball.k).clamp(1e-3, 1e3);
    let sweep = apex.yd * slip.half_period(params, k_avg) / (2.0 * params.leg_length());
    let phi_n = sweep.clamp(-0.95, 0.95).asin();
    let u = SlipControl::new(
        phi_n + ball.theta,
        k_avg / ratio.sqrt(),
        k_avg * ratio.sqrt(),
    );
    slip.clamp(&u)
}

/// Options of the deadbeat iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadbeatOptions {
    /// Stop when every residual component is within this, (m, m, m/s).
    pub tolerance: Real,
    /// Largest number of Gauss-Newton iterations.
    pub max_iterations: usize,
    /// Forward-difference step in `x = (phi, ln K_c, ln K_d)`.
    pub difference_step: Real,
}

impl Default for DeadbeatOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 30,
            difference_step: 1e-7,
        }
    }
}

/// The result of one deadbeat solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeadbeatSolution {
    /// The best control found (inside the limits).
    pub control: SlipControl,
    /// Its next apex on flat ground (`None` when no control in the limits gave a hop).
    pub apex: Option<Apex>,
    /// `max |F_slip(X, u) - X_g|` over `(y, z, yd)` (infinite without a hop).
    pub residual: Real,
    /// Gauss-Newton iterations made.
    pub iterations: usize,
    /// Apex-map evaluations made.
    pub evaluations: usize,
}

impl DeadbeatSolution {
    /// The better of two solves of one problem: `other` where its residual is smaller, else
    /// `self`; iterations and evaluations summed over both.
    pub fn or_better(self, other: DeadbeatSolution) -> DeadbeatSolution {
        let best = if other.residual < self.residual {
            other
        } else {
            self
        };
        DeadbeatSolution {
            iterations: self.iterations + other.iterations,
            evaluations: self.evaluations + other.evaluations,
            ..best
        }
    }
}

struct Problem<'a> {
    params: &'a Params,
    slip: &'a SlipParams,
    apex: &'a Apex,
    goal: Vector3,
    ground: Real,
    lo: Vector3,
    hi: Vector3,
    evaluations: usize,
}

impl Problem<'_> {
    fn control(x: Vector3) -> SlipControl {
        SlipControl::new(x.x, x.y.exp(), x.z.exp())
    }

    fn residual(&mut self, x: Vector3) -> Option<Vector3> {
        self.evaluations += 1;
        let next = apex_map(
            self.params,
            self.slip,
            self.apex,
            &Self::control(x),
            self.ground,
        )?;
        let r = next.to_vec3() - self.goal;
        r.is_finite().then_some(r)
    }

    fn clamp(&self, x: Vector3) -> Vector3 {
        x.clamp(self.lo, self.hi)
    }
}

/// Solves `x = J^-1 b` restricted to the free variables (least squares), zero for fixed ones.
fn solve_free(j: &[Vector3; 3], r: Vector3, free: [bool; 3]) -> Option<Vector3> {
    // Columns of J are the partial derivatives; `j[c]` is column c.
    let idx: Vec<usize> = (0..3).filter(|&i| free[i]).collect();
    let mut dx = Vector3::ZERO;
    match idx.len() {
        3 => {
            let m = hop_dynamics::math::Matrix3::from_cols(j[0], j[1], j[2]);
            let det = m.determinant();
            if !(det.abs() > 1e-300) {
                return None;
            }
            dx = -(m.inverse() * r);
        }
        2 => {
            let (a, b) = (j[idx[0]], j[idx[1]]);
            let normal = Matrix2::from_cols(
                hop_dynamics::Vector2::new(a.dot(a), a.dot(b)),
                hop_dynamics::Vector2::new(a.dot(b), b.dot(b)),
            );
            if !(normal.determinant().abs() > 1e-300) {
                return None;
            }
            let rhs = hop_dynamics::Vector2::new(-a.dot(r), -b.dot(r));
            let sol = normal.inverse() * rhs;
            dx[idx[0]] = sol.x;
            dx[idx[1]] = sol.y;
        }
        1 => {
            let a = j[idx[0]];
            let n = a.dot(a);
            if !(n > 0.0) {
                return None;
            }
            dx[idx[0]] = -a.dot(r) / n;
        }
        _ => return None,
    }
    dx.is_finite().then_some(dx)
}

/// The SLIP controls in the limits whose next apex from `apex` over flat ground at `ground` is
/// `goal`, started from `start` (see the module doc).
pub fn solve(
    params: &Params,
    slip: &SlipParams,
    apex: &Apex,
    goal: &Apex,
    ground: Real,
    start: &SlipControl,
    options: &DeadbeatOptions,
) -> DeadbeatSolution {
    let a = slip.limits.touchdown_angle;
    let k = slip.limits.stiffness;
    let mut p = Problem {
        params,
        slip,
        apex,
        goal: goal.to_vec3(),
        ground,
        lo: Vector3::new(a.lo, k.lo.ln(), k.lo.ln()),
        hi: Vector3::new(a.hi, k.hi.ln(), k.hi.ln()),
        evaluations: 0,
    };
    let start = slip.clamp(start);
    let mut x = p.clamp(Vector3::new(
        start.touchdown_angle,
        start.compression.ln(),
        start.decompression.ln(),
    ));
    let mut r = p.residual(x);
    if r.is_none() {
        let n = slip.neutral();
        x = Vector3::new(n.touchdown_angle, n.compression.ln(), n.decompression.ln());
        r = p.residual(x);
    }
    let Some(mut r) = r else {
        return DeadbeatSolution {
            control: Problem::control(x),
            apex: None,
            residual: Real::INFINITY,
            iterations: 0,
            evaluations: p.evaluations,
        };
    };
    let mut iterations = 0;
    while r.abs().max_element() > options.tolerance && iterations < options.max_iterations {
        iterations += 1;
        // Jacobian columns by forward (or, at an upper bound / failure, backward) differences.
        let mut j = [Vector3::ZERO; 3];
        let mut ok = true;
        for (c, col) in j.iter_mut().enumerate() {
            let mut e = Vector3::ZERO;
            e[c] = options.difference_step;
            let forward = x + e;
            let column = if forward[c] <= p.hi[c] {
                p.residual(forward)
                    .map(|rf| (rf - r) / options.difference_step)
            } else {
                None
            };
            let column = column.or_else(|| {
                p.residual(x - e)
                    .map(|rb| (r - rb) / options.difference_step)
            });
            match column {
                Some(v) => *col = v,
                None => ok = false,
            }
        }
        if !ok {
            break;
        }
        // Newton step, fixing variables on a bound that it would push out.
        let mut free = [true; 3];
        let mut dx = None;
        for _ in 0..3 {
            let Some(step) = solve_free(&j, r, free) else {
                break;
            };
            let mut changed = false;
            for i in 0..3 {
                if free[i]
                    && ((x[i] <= p.lo[i] && step[i] < 0.0) || (x[i] >= p.hi[i] && step[i] > 0.0))
                {
                    free[i] = false;
                    changed = true;
                }
            }
            dx = Some(step);
            if !changed {
                break;
            }
            dx = None;
        }
        let Some(dx) = dx else {
            break;
        };
        // Backtracking on |R|^2 along the clamped step.
        let norm = r.length_squared();
        let mut alpha = 1.0;
        let mut accepted = None;
        for _ in 0..12 {
            let trial = p.clamp(x + alpha * dx);
            if let Some(rt) = p.residual(trial)
                && rt.length_squared() < norm
            {
                accepted = Some((trial, rt));
                break;
            }
            alpha *= 0.5;
        }
        match accepted {
            Some((xn, rn)) => {
                x = xn;
                r = rn;
            }
            None => break,
        }
    }
    let control = slip.clamp(&Problem::control(x));
    DeadbeatSolution {
        control,
        apex: Some(Apex::from_vec3(r + p.goal)),
        residual: r.abs().max_element(),
        iterations,
        evaluations: p.evaluations,
    }
}

/// Starts spread over the limits for [`solve_restarted`]: `angles` touchdown angles times
/// `stiffnesses`^2 pairs `(K_c, K_d)`, evenly spaced in `phi` and in `ln K`, bounds included
/// (one count below 2 gives the midpoint).
pub fn start_grid(slip: &SlipParams, angles: usize, stiffnesses: usize) -> Vec<SlipControl> {
    let a = slip.limits.touchdown_angle;
    let (lo, hi) = (slip.limits.stiffness.lo.ln(), slip.limits.stiffness.hi.ln());
    let at = |lo: Real, hi: Real, i: usize, n: usize| {
        if n < 2 {
            0.5 * (lo + hi)
        } else {
            lo + (hi - lo) * i as Real / (n - 1) as Real
        }
    };
    let mut starts = Vec::with_capacity(angles * stiffnesses * stiffnesses);
    for i in 0..angles.max(1) {
        for c in 0..stiffnesses.max(1) {
            for d in 0..stiffnesses.max(1) {
                // Clamped: `exp(ln K)` may round past a bound.
                starts.push(slip.clamp(&SlipControl::new(
                    at(a.lo, a.hi, i, angles),
                    at(lo, hi, c, stiffnesses).exp(),
                    at(lo, hi, d, stiffnesses).exp(),
                )));
            }
        }
    }
    starts
}

/// [`solve`] from each of `starts` in turn until one is within the tolerance: that solution, or
/// else the one with the smallest residual (iterations and evaluations summed over every solve
/// made; no start gives no hop, an infinite residual).
pub fn solve_restarted(
    params: &Params,
    slip: &SlipParams,
    apex: &Apex,
    goal: &Apex,
    ground: Real,
    starts: &[SlipControl],
    options: &DeadbeatOptions,
) -> DeadbeatSolution {
    let mut best: Option<DeadbeatSolution> = None;
    for start in starts {
        let sol = solve(params, slip, apex, goal, ground, start, options);
        let done = sol.residual <= options.tolerance;
        best = Some(best.map_or(sol, |b| b.or_better(sol)));
        if done {
            break;
        }
    }
    best.unwrap_or(DeadbeatSolution {
        control: slip.neutral(),
        apex: None,
        residual: Real::INFINITY,
        iterations: 0,
        evaluations: 0,
    })
}
