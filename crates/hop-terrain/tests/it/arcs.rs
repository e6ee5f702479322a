//! `arc_is_free` and `first_contact` on the hand-made `showcase` terrain: for every edge, arcs
//! passing just above (+1e-6, +1e-9) and just below (-1e-6, -1e-9) the higher corner, in both directions of
//! travel and for several speeds; vertical drops (`yd = 0`) onto, left and right of every edge;
//! and a few named situations (thin wall, tall wall, holes, off the map).
//!
//! The arc from apex `(y0, z0)` with speed `yd` is `z(y) = z0 - g (y - y0)^2 / (2 yd^2)`; each
//! case puts the apex over the near piece at a horizontal distance `dx` from the edge `e` and sets
//! `z0` so that `z(e) = max(h_near, h_far) + margin`.

use hop_dynamics::Real;
use hop_terrain::{Contact, ContactKind, Surface, Terrain};

use crate::common::{G, all_pieces, next_down, next_up, showcase};

type Piece4 = (Real, Real, Real, Option<usize>);

/// The contact kind for landing on `p`.
fn landing_kind(t: &Terrain, p: Piece4) -> ContactKind {
    match p.3 {
        None => ContactKind::OffMap,
        Some(j) => match t.pieces()[j].surface {
            Surface::Ground => ContactKind::Ground(j),
            Surface::Hole => ContactKind::Hole(j),
        },
    }
}

fn wall_kind(p: Piece4) -> ContactKind {
    match p.3 {
        None => ContactKind::OffMap,
        Some(j) => ContactKind::Wall(j),
    }
}

/// Horizontal position where the arc reaches height `h` (after the apex).
fn reach(y0: Real, z0: Real, yd: Real, h: Real) -> Real {
    y0 + yd * (2.0 * (z0 - h) / G).sqrt()
}

fn close(a: Real, b: Real, tol: Real) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn arcs_just_clearing_and_just_failing_every_edge() {
    let t = showcase();
    let all = all_pieces(&t);
    let mut cases = 0;
    for w in all.windows(2) {
        let (left, right) = (w[0], w[1]);
        let e = left.1;
        for dir in [1.0, -1.0] {
            let (near, far) = if dir > 0.0 {
                (left, right)
            } else {
                (right, left)
            };
            let (hn, hf) = (near.2, far.2);
            let top = hn.max(hf);
            let near_len = near.1 - near.0;
            for speed in [0.3, 1.0, 2.5] {
                for dx in [0.4 * near_len.min(2.0), 0.01] {
                    let yd = dir * speed;
                    let y0 = e - dir * dx;
                    for margin in [1e-6, -1e-6, 1e-9, -1e-9] {
                        cases += 1;
                        let z0 = top + margin + G * dx * dx / (2.0 * speed * speed);
                        let ctx = format!("edge {e}, yd {yd}, dx {dx}, margin {margin}");
                        // Down to the corner's level the arc is always free (it ends before the
                        // edge, or on the near piece at its height).
                        assert!(
                            t.arc_is_free(y0, z0, yd, top, G),
                            "{ctx}: to the corner level"
                        );
                        let c = t.first_contact(y0, z0, yd, G);
                        if margin > 0.0 {
                            // Clears: free just below the corner level, contact beyond the edge.
                            assert!(t.arc_is_free(y0, z0, yd, top + 0.5 * margin, G), "{ctx}");
                            assert!(dir * (c.point.x - e) > 0.0, "{ctx}: contact {c:?}");
                            if hf >= hn {
                                // Lands on the far piece, just beyond the edge.
                                let y = reach(y0, z0, yd, hf);
                                assert!(
                                    close(c.point.x, y, 1e-9) && close(c.point.y, hf, 1e-12),
                                    "{ctx}: {c:?}"
                                );
                                assert_eq!(c.kind, landing_kind(&t, far), "{ctx}");
                            }
                        } else {
                            assert!(!t.arc_is_free(y0, z0, yd, top + 2.0 * margin, G), "{ctx}");
                            if hf > hn {
                                // Hits the far piece's face at the edge, 1e-6 below its top.
                                let expected = Contact {
                                    point: (e, hf + margin).into(),
                                    kind: wall_kind(far),
                                };
                                assert_eq!(c.kind, expected.kind, "{ctx}");
                                assert_eq!(c.point.x, e, "{ctx}");
                                assert!(close(c.point.y, hf + margin, 1e-9), "{ctx}: {c:?}");
                            } else {
                                // Lands on the near piece just before the edge.
                                let y = reach(y0, z0, yd, hn);
                                assert!(dir * (c.point.x - e) < 0.0, "{ctx}: {c:?}");
                                assert!(
                                    close(c.point.x, y, 1e-9) && close(c.point.y, hn, 1e-12),
                                    "{ctx}: {c:?}"
                                );
                                assert_eq!(c.kind, landing_kind(&t, near), "{ctx}");
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!(cases, 13 * 2 * 3 * 2 * 4);
}

#[test]
fn vertical_drops_around_every_edge() {
    let t = showcase();
    let all = all_pieces(&t);
    for w in all.windows(2) {
        let (left, right) = (w[0], w[1]);
        let e = left.1;
        let on = if left.2 > right.2 { left } else { right };
        for (y, p) in [
            (e - 1e-6, left),
            (next_down(e), left),
            (e, on),
            (next_up(e), right),
            (e + 1e-6, right),
        ] {
            let h = p.2;
            let ctx = format!("drop at {y} (edge {e})");
            assert!(t.arc_is_free(y, h + 1.0, 0.0, h, G), "{ctx}");
            assert!(t.arc_is_free(y, h + 1.0, 0.0, h + 1e-6, G), "{ctx}");
            assert!(!t.arc_is_free(y, h + 1.0, 0.0, h - 1e-6, G), "{ctx}");
            assert!(!t.arc_is_free(y, h + 1.0, 0.0, next_down(h), G), "{ctx}");
            let c = t.first_contact(y, h + 1.0, 0.0, G);
            assert_eq!((c.point.x, c.point.y), (y, h), "{ctx}: {c:?}");
            assert_eq!(c.kind, landing_kind(&t, p), "{ctx}");
            // Starting exactly on the surface is allowed (touching), one ulp below is inside.
            assert_eq!(t.first_contact(y, h, 0.0, G).point.y, h, "{ctx}");
            let inside = t.first_contact(y, next_down(h), 0.0, G);
            assert_eq!(inside.kind, ContactKind::Inside, "{ctx}");
            assert_eq!((inside.point.x, inside.point.y), (y, next_down(h)));
        }
    }
}

#[test]
fn thin_wall_cleared_landed_on_or_hit() {
    let t = showcase();
    // Apex at y = 5, clearing both corners of [6, 6.05] at 1.5: lands on piece 4 (h 0.2).
    let (y0, yd) = (5.0, 3.0);
    let z0 = 1.5 + 1e-6 + G * 1.05 * 1.05 / (2.0 * 9.0);
    assert!(t.arc_is_free(y0, z0, yd, 0.2, G));
    assert!(!t.arc_is_free(y0, z0, yd, 0.2 - 1e-6, G));
    let c = t.first_contact(y0, z0, yd, G);
    assert_eq!(c.kind, ContactKind::Ground(4));
    assert!(close(c.point.x, reach(y0, z0, yd, 0.2), 1e-12) && c.point.y == 0.2);
    // Clearing the left corner only: lands on top of the thin wall.
    let z0 = 1.5 + 1e-6 + G * 1.0 / (2.0 * 9.0);
    let c = t.first_contact(y0, z0, yd, G);
    assert_eq!(c.kind, ContactKind::Ground(3));
    assert!((6.0..=6.05).contains(&c.point.x));
    // Missing the left corner by 1e-6: the face.
    let z0 = 1.5 - 1e-6 + G * 1.0 / (2.0 * 9.0);
    let c = t.first_contact(y0, z0, yd, G);
    assert_eq!(c.kind, ContactKind::Wall(3));
    assert_eq!(c.point.x, 6.0);
    // The same from the right, travelling left: apex at 7, right corner at 6.05.
    let z0 = 1.5 - 1e-6 + G * 0.95 * 0.95 / (2.0 * 9.0);
    let c = t.first_contact(7.0, z0, -yd, G);
    assert_eq!(c.kind, ContactKind::Wall(3));
    assert_eq!(c.point.x, 6.05);
    assert!(!t.arc_is_free(7.0, z0, -yd, 0.2, G));
    assert!(t.arc_is_free(7.0, z0 + 2e-6, -yd, 1.5, G));
}

#[test]
fn tall_wall_face_far_below_its_top() {
    let t = showcase();
    // From apex (11.2, 2.0) at 2 m/s: at y = 12 the arc is at 2 - g 0.64 / 8 = 1.2152 < 3.
    let c = t.first_contact(11.2, 2.0, 2.0, G);
    assert_eq!(c.kind, ContactKind::Wall(9));
    assert_eq!(c.point.x, 12.0);
    assert!(close(c.point.y, 2.0 - G * 0.64 / 8.0, 1e-12));
    assert!(!t.arc_is_free(11.2, 2.0, 2.0, 0.3, G));
    // Reaching the level 1.9 happens before the wall.
    assert!(t.arc_is_free(11.2, 2.0, 2.0, 1.9, G));
    // From the other side, travelling left.
    let c = t.first_contact(13.8, 2.0, -2.0, G);
    assert_eq!(c.kind, ContactKind::Wall(9));
    assert_eq!(c.point.x, 13.0);
    // Over the top: apex above 3 over the wall itself lands on it.
    let c = t.first_contact(12.5, 3.2, 0.5, G);
    assert_eq!(c.kind, ContactKind::Ground(9));
}

#[test]
fn holes_and_off_map() {
    let t = showcase();
    // Into the gap hole (8, 9), floor -0.8, from the left: arc at 8 just above 0.2.
    let z0 = 0.2 + 1e-6 + G * 0.25 / (2.0 * 0.25);
    let c = t.first_contact(7.5, z0, 0.5, G);
    assert_eq!(c.kind, ContactKind::Hole(5));
    assert_eq!(c.point.y, -0.8);
    // From (7.5, 1.0) at 3 m/s the arc is at 1 - g 2.25 / 18 = -0.226 at y = 9: above the gap's
    // floor there, below the top of piece 6 (0.3): it hits piece 6's face.
    let c = t.first_contact(7.5, 1.0, 3.0, G);
    assert_eq!(c.kind, ContactKind::Wall(6));
    assert_eq!(c.point.x, 9.0);
    assert!(close(c.point.y, 1.0 - G * 2.25 / 18.0, 1e-12));
    assert!(!t.arc_is_free(7.5, 1.0, 3.0, -0.5, G));
    assert!(
        t.arc_is_free(7.5, 1.0, 3.0, 0.0, G),
        "the level 0 is reached over the gap"
    );
    // Into the given hole (10, 11), floor -0.5.
    let c = t.first_contact(10.5, 1.0, 0.1, G);
    assert_eq!(c.kind, ContactKind::Hole(7));
    assert!(close(c.point.x, reach(10.5, 1.0, 0.1, -0.5), 1e-12));
    // Off the map on the right and on the left.
    let c = t.first_contact(15.9, 0.5, 1.0, G);
    assert_eq!(c.kind, ContactKind::OffMap);
    assert_eq!(c.point.y, -1.5);
    assert!(c.point.x > 16.0);
    let c = t.first_contact(0.1, 0.5, -1.0, G);
    assert_eq!(c.kind, ContactKind::OffMap);
    assert!(c.point.x < 0.0);
    // From off the map onto the map (the face of piece 0 from outside).
    let c = t.first_contact(-0.3, 0.0, 1.0, G);
    assert_eq!(c.kind, ContactKind::Wall(0));
    assert_eq!(c.point.x, 0.0);
    let c = t.first_contact(-0.3, 0.5, 2.0, G);
    assert_eq!(c.kind, ContactKind::Ground(0));
    // An apex below the surface.
    let c = t.first_contact(12.5, 2.0, 1.0, G);
    assert_eq!(c.kind, ContactKind::Inside);
    assert!(!t.arc_is_free(12.5, 2.0, 1.0, 1.0, G));
    assert!(
        !t.arc_is_free(1.0, 1.0, 1.0, 1.5, G),
        "z_end above the apex"
    );
}

/// Non-finite inputs or a bad gravity: the free-space query must not answer "free" and the
/// contact query must not panic (both did before the fix: `true`, and an out-of-bounds index).
#[test]
fn non_finite_inputs_are_never_free() {
    let t = showcase();
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for b in bad {
        assert!(!t.arc_is_free(b, 1.0, 1.0, 0.0, G), "y = {b}");
        assert!(!t.arc_is_free(1.0, b, 1.0, 0.0, G), "z = {b}");
        assert!(!t.arc_is_free(1.0, 1.0, b, 0.0, G), "yd = {b}");
        assert!(!t.arc_is_free(1.0, 1.0, 1.0, b, G), "z_end = {b}");
        assert!(!t.arc_is_free(1.0, 1.0, 1.0, 0.0, b), "g = {b}");
        assert_eq!(
            t.first_contact(b, 1.0, 1.0, G).kind,
            ContactKind::Inside,
            "y = {b}"
        );
        assert_eq!(
            t.first_contact(1.0, b, 1.0, G).kind,
            ContactKind::Inside,
            "z = {b}"
        );
        assert_eq!(
            t.first_contact(1.0, 1.0, b, G).kind,
            ContactKind::Inside,
            "yd = {b}"
        );
        assert_eq!(
            t.first_contact(1.0, 1.0, 1.0, b).kind,
            ContactKind::Inside,
            "g = {b}"
        );
    }
    for g in [0.0, -9.81] {
        assert!(!t.arc_is_free(1.0, 1.0, 1.0, 0.0, g), "g = {g}");
        assert_eq!(
            t.first_contact(1.0, 1.0, -1.0, g).kind,
            ContactKind::Inside,
            "g = {g}"
        );
    }
}

/// Arcs that end exactly on an edge (with `g = 8` the numbers are exact in binary): the end point
/// is on the boundary, where the surface takes the higher neighbour.
#[test]
fn arcs_ending_exactly_on_an_edge() {
    let t = showcase();
    let g = 8.0;
    // From (1, 1.25) at 2 m/s: t_end = sqrt(2 * 1 / 8) = 0.5, ends at (2, 0.25), on the face of
    // the step up [2, 4] at 0.5.
    assert!(!t.arc_is_free(1.0, 1.25, 2.0, 0.25, g));
    assert!(t.arc_is_free(1.0, 1.25, 2.0, 0.5, g));
    let c = t.first_contact(1.0, 1.25, 2.0, g);
    assert_eq!(c.kind, ContactKind::Wall(1));
    assert_eq!((c.point.x, c.point.y), (2.0, 0.25));
    // Travelling left from (5, 1.25) down to (4, 0.25): the corner of the step [2, 4] at 0.5.
    assert!(!t.arc_is_free(5.0, 1.25, -2.0, 0.25, g));
    let c = t.first_contact(5.0, 1.25, -2.0, g);
    assert_eq!(c.kind, ContactKind::Wall(1));
    assert_eq!((c.point.x, c.point.y), (4.0, 0.25));
    // Ending exactly on the corner of a step down is touching: free.
    assert!(
        t.arc_is_free(3.0, 1.5, 2.0, 0.5, g),
        "(3, 1.5) -> (4, 0.5), the corner of [2, 4]"
    );
    assert!(
        t.arc_is_free(3.0, 1.5, -2.0, 0.5, g),
        "(3, 1.5) -> (2, 0.5), the corner of [2, 4]"
    );
    // The apex exactly above an edge, travelling away from the higher side.
    assert!(t.arc_is_free(4.0, 1.0, 1.0, 0.2, g));
    assert!(!t.arc_is_free(4.0, 1.0, 1.0, 0.2 - 1e-9, g));
    assert_eq!(
        t.first_contact(4.0, 1.0, 1.0, g).kind,
        ContactKind::Ground(2)
    );
    assert_eq!(
        t.first_contact(4.0, 1.0, -1.0, g).kind,
        ContactKind::Ground(1)
    );
    assert_eq!(
        t.first_contact(2.0, 1.0, 1.0, g).kind,
        ContactKind::Ground(1)
    );
    assert_eq!(
        t.first_contact(2.0, 1.0, -1.0, g).kind,
        ContactKind::Ground(0)
    );
    assert_eq!(
        t.first_contact(2.0, 1.0, 0.0, g).kind,
        ContactKind::Ground(1)
    );
    assert_eq!(
        t.first_contact(4.0, 1.0, 0.0, g).kind,
        ContactKind::Ground(1)
    );
}

/// A window answers `arc_is_free` exactly as the whole terrain does, for arcs inside it (searched
/// over its pieces), across it and outside it (searched over the whole map), on random terrains.
/// A window answers every arc as the whole terrain, with and without a margin; a margin of 0 is
/// `arc_is_free`, and a wider margin refuses more arcs, never fewer.
#[test]
fn a_window_answers_arcs_as_the_terrain() {
    let mut rng = crate::common::Rng::new(41);
    let mut inside = 0;
    let (mut refused_by_margin, mut cases) = (0, 0);
    for _ in 0..40 {
        let t = crate::common::random_terrain(&mut rng);
        let (lo_map, hi_map) = t.extent();
        for _ in 0..20 {
            let a = rng.range(lo_map - 1.0, hi_map + 1.0);
            let b = a + rng.range(0.0, 3.0);
            let window = t.window(a, b);
            for _ in 0..50 {
                let y = rng.range(a - 0.5, b + 0.5);
                let z_end = rng.range(-1.0, 2.0);
                let z = z_end + rng.range(0.0, 2.0);
                let yd = if rng.chance(0.05) {
                    0.0
                } else {
                    rng.range(-3.0, 3.0)
                };
                let want = t.arc_is_free(y, z, yd, z_end, G);
                assert_eq!(
                    window.arc_is_free(y, z, yd, z_end, G),
                    want,
                    "{y} {z} {yd} {z_end}"
                );
                assert_eq!(t.arc_clears(y, z, yd, z_end, G, 0.0), want);
                let mut previous = want;
                for margin in [1e-9, 1e-3, 0.1] {
                    let clears = t.arc_clears(y, z, yd, z_end, G, margin);
                    assert_eq!(
                        window.arc_clears(y, z, yd, z_end, G, margin),
                        clears,
                        "{y} {z} {yd} {z_end} {margin}"
                    );
                    assert!(!clears || previous, "{y} {z} {yd} {z_end} {margin}");
                    refused_by_margin += usize::from(previous && !clears);
                    previous = clears;
                    cases += 1;
                }
                let y_end = y + yd * (2.0 * (z - z_end) / G).sqrt();
                inside += usize::from(a <= y.min(y_end) && y.max(y_end) <= b);
            }
        }
    }
    assert!(inside > 1000, "{inside} arcs inside their windows");
    assert!(refused_by_margin > 100, "{refused_by_margin} of {cases}");
}

#[test]
fn a_margin_refuses_arcs_that_graze_a_corner_or_end_at_a_face() {
    let t = showcase();
    // Over the thin wall [6, 6.05] at 1.5, descending to the right: lowest over it at its
    // right corner, `delta` above it.
    let (yd, y0) = (2.0, 5.95);
    let over_corner = |delta: Real| 1.5 + delta + G * (6.05 - y0) * (6.05 - y0) / (2.0 * yd * yd);
    for (delta, free, clears) in [
        (1e-12, true, false),
        (1e-6, true, true),
        (-1e-12, false, false),
    ] {
        let z0 = over_corner(delta);
        assert_eq!(t.arc_is_free(y0, z0, yd, 0.2, G), free, "{delta}");
        assert_eq!(t.arc_clears(y0, z0, yd, 0.2, G, 1e-9), clears, "{delta}");
    }
    // A descent onto [0, 2] at 0 that ends `gap` before the face of [2, 4] at 0.5.
    let (yd, z0) = (1.0, 0.5);
    let fall = yd * (2.0 * z0 / G).sqrt();
    for (gap, clears) in [(1e-12, false), (1e-6, true)] {
        let y0 = 2.0 - gap - fall;
        assert!(t.arc_is_free(y0, z0, yd, 0.0, G), "{gap}");
        assert_eq!(t.arc_clears(y0, z0, yd, 0.0, G, 1e-9), clears, "{gap}");
    }
}
