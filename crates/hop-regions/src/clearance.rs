//! Clearance: the smallest distance between a planned flight and the virtual terrain.
//!
//! A half-arc from the apex `(y_a, z_a)` with horizontal speed `u` down to the level `z_e` is
//! `r(t) = (y_a + u t, z_a - g t^2 / 2)`, `t in [0, T]`, `T = sqrt(2 (z_a - z_e) / g)` (an ascent
//! is the half-arc from its apex with the negated speed). Every piece of the virtual terrain higher
//! than `z_e` is an obstacle: the region `[s, e] x (-inf, h]` below its top. The distance from the
//! arc to such a region is, exactly,
//! ```text
//! min( d(r(0)), d(r(T)), min_t |r(t) - c| over both top corners c )
//! ```
//! (over the points above the top the distance `z(t) - h` is concave in `t`, beside a face
//! `|y(t) - s|` is linear, so both reach their minimum where the point enters a corner's zone or
//! at an end). The distance to a corner `c` is smallest at a root of
//! `(g^2/2) t^3 + (u^2 - g (z_a - c_z)) t + u (y_a - c_y) = 0`, solved in closed form (Cardano, or
//! the trigonometric form for three real roots). Pieces at or below `z_e` cannot come closer than
//! the arc's own end, which touches its surface by design, and are left out.

use hop_dynamics::map::{liftoff_position, liftoff_velocity};
use hop_dynamics::{Apex, Real};

use crate::policy::{Model, Policy};

/// Clearance (m) that counts as full safety in [`handover_safety`]: a flight this far or farther
/// from the terrain scores 0.5, closer ones proportionally less.
pub const CLEARANCE_SCALE: Real = 0.2;

/// Distance from the point `(y, z)` to the region `[s, e] x (-inf, h]`.
fn point_to_block(y: Real, z: Real, s: Real, e: Real, h: Real) -> Real {
    let dy = (s - y).max(y - e).max(0.0);
    let dz = (z - h).max(0.0);
    dy.hypot(dz)
}

/// The real roots of `t^3 + p t + q = 0` (one or three, closed form).
fn depressed_cubic_roots(p: Real, q: Real) -> ([Real; 3], usize) {
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    if disc >= 0.0 {
        let sq = disc.sqrt();
        let t = (-q / 2.0 + sq).cbrt() + (-q / 2.0 - sq).cbrt();
        ([t, 0.0, 0.0], 1)
    } else {
        // Three real roots (p < 0).
        let m = 2.0 * (-p / 3.0).sqrt();
        let arg = (3.0 * q / (p * m)).clamp(-1.0, 1.0);
        let phi = arg.acos() / 3.0;
        let tau = 2.0 * std::f64::consts::PI / 3.0;
        (
            [
                m * phi.cos(),
                m * (phi - tau).cos(),
                m * (phi - 2.0 * tau).cos(),
            ],
            3,
        )
    }
}

/// The smallest distance from the half-arc from the apex `(y, z)` with horizontal speed `yd` down
/// to `z_end` to the pieces of `model`'s virtual terrain higher than `z_end` (exact; see the module
/// docs). `Real::INFINITY` when no piece is higher, `0` when the arc meets one, `NaN`-free: a
/// state below `z_end` or a non-finite input gives `0`.
pub fn arc_clearance(model: &Model, y: Real, z: Real, yd: Real, z_end: Real) -> Real {
    let g = model.gravity();
    if !(y.is_finite() && z.is_finite() && yd.is_finite() && z_end.is_finite() && z >= z_end) {
        return 0.0;
    }
    if !model.surface().arc_is_free(y, z, yd, z_end, g) {
        return 0.0;
    }
    free_arc_clearance(model, y, z, yd, z_end, Real::INFINITY)
}

/// [`arc_clearance`] of an arc known to be free (`Terrain::arc_is_free`), capped: `min(c, cap)`
/// for `c` the arc's clearance, bit for bit (pieces at least `cap` away are not visited; a piece
/// skipped has a computed distance at least the best so far, so the minimum is the same).
fn free_arc_clearance(model: &Model, y: Real, z: Real, yd: Real, z_end: Real, cap: Real) -> Real {
    let g = model.gravity();
    let t_end = (2.0 * (z - z_end) / g).sqrt();
    let at = |t: Real| (y + yd * t, z - 0.5 * g * t * t);
    let (end_y, end_z) = at(t_end);
    let (span_lo, span_hi) = if y <= end_y { (y, end_y) } else { (end_y, y) };
    // Pieces are sorted and disjoint: start with those over the arc's span, then walk outwards
    // while the horizontal gap is below the best distance so far (a piece farther than that
    // cannot come closer). `O(pieces near the arc)`, and the same minimum as over all pieces.
    let pieces = model.surface().pieces();
    let first = pieces.partition_point(|p| p.end < span_lo);
    let mut best = cap;
    let visit = |piece: &hop_terrain::Piece, best: &mut Real| {
        let h = piece.height;
        let (s, e) = (piece.start, piece.end);
        // The horizontal gap to the arc's span bounds the distance from below.
        if h <= z_end || s - span_hi >= *best || span_lo - e >= *best {
            return;
        }
        // So does the height above the top of the arc's part within `best` of the piece in `y`
        // (lowest at its end nearest the arc's end; the arc's other points are farther than
        // `best` sideways), with a margin far above round-off: such a piece cannot lower `best`.
        if best.is_finite() && yd != 0.0 {
            let reach = if yd > 0.0 {
                (e + *best).min(end_y)
            } else {
                (s - *best).max(end_y)
            };
            let t = ((reach - y) / yd).clamp(0.0, t_end);
            if z - 0.5 * g * t * t - h >= *best + 1e-9 {
                return;
            }
        }
        *best = best
            .min(point_to_block(y, z, s, e, h))
            .min(point_to_block(end_y, end_z, s, e, h));
        for corner_y in [s, e] {
            // (g^2/2) t^3 + (u^2 - g dz) t + u dy = 0, as t^3 + p t + q = 0.
            let dy = y - corner_y;
            let dz = z - h;
            let p = 2.0 * (yd * yd - g * dz) / (g * g);
            let q = 2.0 * yd * dy / (g * g);
            let (roots, n) = depressed_cubic_roots(p, q);
            for &t in &roots[..n] {
                if (0.0..=t_end).contains(&t) {
                    let (ry, rz) = at(t);
                    *best = best.min(point_to_block(ry, rz, s, e, h));
                }
            }
        }
    };
    let first = first.min(pieces.len());
    for piece in &pieces[first..] {
        if best == 0.0 || piece.start - span_hi >= best {
            break;
        }
        visit(piece, &mut best);
    }
    for piece in pieces[..first].iter().rev() {
        if best == 0.0 || span_lo - piece.end >= best {
            break;
        }
        visit(piece, &mut best);
    }
    best
}

impl Policy {
    /// Clearance (m) of the ascent this policy makes to reach the goal apex `apex`: the arc from
    /// the liftoff point `y_lo = y* - yd* s / g` on the policy's virtual surface up to `apex`,
    /// against the pieces higher than that surface (the liftoff point's horizontal gap to a wall
    /// ahead, the stance shift's end, is the arc's end). `0` when `apex` cannot be reached.
    pub fn ascent_clearance(&self, model: &Model, apex: &Apex) -> Real {
        let params = model.params();
        if liftoff_velocity(params, apex, self.surface_height())
            .map(|v| liftoff_position(params, apex, v))
            .is_none()
        {
            return 0.0;
        }
        arc_clearance(model, apex.y, apex.z, -apex.yd, self.surface_height())
    }

    /// Clearance (m) of the descent from `apex` onto this policy's virtual surface, against the
    /// pieces higher than that surface (a touchdown at a wall's foot has clearance 0).
    pub fn descent_clearance(&self, model: &Model, apex: &Apex) -> Real {
        arc_clearance(model, apex.y, apex.z, apex.yd, self.surface_height())
    }
}

/// How safely `from` hands over to `to` at the apex `x` (a point of `G_f(from) ∩ D(to)`), in
/// `(0, 0.5]`: the smaller of `to`'s [`Policy::safety_depth`] and the flight's clearance
/// `c = min(ascent_clearance, descent_clearance)` as `0.5 min(1, c / CLEARANCE_SCALE)`.
/// The witness search keeps, of the points of an intersection, the one where this is largest.
pub fn handover_safety(model: &Model, from: &Policy, to: &Policy, x: &Apex) -> Real {
    let clearance = from
        .ascent_clearance(model, x)
        .min(to.descent_clearance(model, x));
    let room = 0.5 * (clearance / CLEARANCE_SCALE).min(1.0);
    to.safety_depth(model, x).min(room)
}

/// [`handover_safety`] of a point known to pass `to.domain_contains` and `from.goal_contains`
/// (so both of its arcs are free), when it is at least `floor`: `Some` of exactly
/// `handover_safety(model, from, to, x)` when that is `>= floor`, `None` when it is below.
///
/// Cheaper: the arcs are not checked again, no clearance is computed when `to`'s safety depth
/// is already below `floor`, and each clearance is capped where it stops mattering (the room
/// term `0.5 min(1, c / CLEARANCE_SCALE)` at the cap is at least the safety depth, so a farther
/// piece cannot change the minimum).
pub fn handover_safety_at_least(
    model: &Model,
    from: &Policy,
    to: &Policy,
    x: &Apex,
    floor: Real,
) -> Option<Real> {
    let safety = to.safety_depth(model, x);
    if safety < floor {
        return None;
    }
    let room = |c: Real| 0.5 * (c / CLEARANCE_SCALE).min(1.0);
    if !(x.y.is_finite() && x.z.is_finite() && x.yd.is_finite()) {
        return (safety.min(0.0) >= floor).then_some(safety.min(0.0));
    }
    // The smallest clearance whose room is at least the safety depth (checked in floating point).
    let mut cap = (2.0 * CLEARANCE_SCALE * safety).min(CLEARANCE_SCALE) * (1.0 + 1e-12);
    if !(cap.is_finite() && room(cap) >= safety) {
        cap = Real::INFINITY;
    }
    let arc = |yd: Real, z_end: Real, cap: Real| {
        if x.z >= z_end && z_end.is_finite() {
            free_arc_clearance(model, x.y, x.z, yd, z_end, cap)
        } else {
            0.0
        }
    };
    let ascent = arc(-x.yd, from.surface_height(), cap);
    if room(ascent) < floor {
        return None;
    }
    let clearance = ascent.min(arc(x.yd, to.surface_height(), cap.min(ascent)));
    let depth = safety.min(room(clearance));
    (depth >= floor).then_some(depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_roots_solve_the_cubic() {
        for &(p, q) in &[
            (-3.0, 1.0),
            (1.0, 2.0),
            (-7.0, -6.0),
            (0.0, -8.0),
            (2.5, 0.0),
        ] {
            let (roots, n) = depressed_cubic_roots(p, q);
            assert!(n >= 1);
            for &t in &roots[..n] {
                let r: Real = t * t * t + p * t + q;
                assert!(r.abs() < 1e-9, "p {p} q {q} t {t} residual {r}");
            }
        }
        assert_eq!(depressed_cubic_roots(-7.0, -6.0).1, 3);
    }

    /// The closed form agrees with a dense sampling of the arc (which can only overestimate).
    #[test]
    fn clearance_matches_a_dense_sampling() {
        use hop_terrain::{PieceSpec, Terrain};
        use rand::{Rng, SeedableRng};
        let terrain = Terrain::new(&[
            PieceSpec::ground(0.0, 1.0, 0.0),
            PieceSpec::ground(1.0, 1.5, 0.6),
            PieceSpec::hole(1.5, 2.0, -1.0),
            PieceSpec::ground(2.0, 3.0, 0.2),
            PieceSpec::ground(3.0, 3.4, 1.1),
            PieceSpec::ground(3.4, 5.0, -0.1),
        ])
        .unwrap();
        let model = Model::new(hop_dynamics::Params::default(), &terrain);
        let g = model.gravity();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut compared = 0;
        for _ in 0..3000 {
            let y = rng.random_range(-0.5..5.5);
            let z_end = [0.4, 0.6, 1.0, 1.2][rng.random_range(0..4)];
            let z = z_end + rng.random_range(0.0..3.0);
            let yd = rng.random_range(-3.0..3.0);
            let exact = arc_clearance(&model, y, z, yd, z_end);
            let t_end = (2.0 * (z - z_end) / g).sqrt();
            let mut sampled = Real::INFINITY;
            const N: usize = 4000;
            for i in 0..=N {
                let t = t_end * i as Real / N as Real;
                let (ry, rz) = (y + yd * t, z - 0.5 * g * t * t);
                for p in model.surface().pieces().iter().filter(|p| p.height > z_end) {
                    sampled = sampled.min(point_to_block(ry, rz, p.start, p.end, p.height));
                }
            }
            if !sampled.is_finite() {
                assert!(exact.is_infinite());
                continue;
            }
            // Sampling step along the arc bounds how far above the true minimum it can be.
            let step = (yd.abs() + g * t_end) * t_end / N as Real;
            assert!(exact <= sampled + 1e-12, "{exact} > sampled {sampled}");
            assert!(
                exact >= sampled - step - 1e-9,
                "{exact} << sampled {sampled}"
            );
            compared += 1;
        }
        assert!(compared > 1000);
    }

    /// The fast hand-over safety answers exactly `handover_safety` (bit for bit) at every floor
    /// at or below it, and `None` above it, on points of `G_f(i) ∩ D(j)` of the paper terrain.
    #[test]
    fn handover_safety_at_least_is_handover_safety_bit_for_bit() {
        use crate::{GenerationParams, generate};
        use rand::{Rng, SeedableRng};
        let model = Model::new(
            hop_dynamics::Params::default(),
            &hop_fixtures::paper_terrain(),
        );
        let policies = generate(&model, &GenerationParams::default())
            .unwrap()
            .policies;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut compared, mut capped) = (0, 0);
        for from in policies.iter().step_by(7) {
            for _ in 0..3 {
                let Some(x) = from.sample_goal(&model, &mut rng, 200) else {
                    continue;
                };
                for to in policies.iter().filter(|p| p.domain_contains(&model, &x)) {
                    let exact = handover_safety(&model, from, to, &x);
                    let fast = handover_safety_at_least(&model, from, to, &x, Real::NEG_INFINITY);
                    assert_eq!(fast.map(Real::to_bits), Some(exact.to_bits()), "{x:?}");
                    capped += usize::from(exact == to.safety_depth(&model, &x));
                    for floor in [
                        exact,
                        exact - 1e-3,
                        exact + 1e-12,
                        rng.random_range(0.0..0.5),
                    ] {
                        let fast = handover_safety_at_least(&model, from, to, &x, floor);
                        let want = (exact >= floor).then_some(exact.to_bits());
                        assert_eq!(fast.map(Real::to_bits), want, "{x:?} floor {floor}");
                    }
                    compared += 1;
                }
            }
        }
        assert!(
            compared > 100 && capped > 10,
            "{compared} compared, {capped} capped"
        );
    }
}
