//! SLIP limits per energy level and speed band (`slip_banded_generations`): inside the ball's
//! limits, sections shorter than the band's shift range, and goals the SLIP deadbeat reaches.

use hop_dynamics::{Interval, Params};
use hop_pipeline::slip_banded_generations;
use hop_regions::{GenerationParams, Kind, Model};
use hop_slip::{DeadbeatOptions, SlipParams};
use hop_terrain::{PieceSpec, Terrain};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The fraction of `n` sampled (state in D, goal in G_f) pairs of the forward policies of
/// `g` on flat ground that the SLIP deadbeat solves to 1e-6.
fn solved_fraction(g: &GenerationParams, n: usize) -> f64 {
    let params = Params::default();
    let slip = SlipParams::default();
    let terrain = Terrain::new(&[PieceSpec::ground(0.0, 3.0, 0.0)]).unwrap();
    let model = Model::new(params, &terrain);
    let generated = hop_regions::generate(&model, g).unwrap();
    let usable: Vec<_> = generated
        .policies
        .iter()
        .filter(|p| p.kind() == Kind::Ff && p.domain_box().is_some() && p.goal_box().is_some())
        .collect();
    assert!(!usable.is_empty());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut solves, mut solved) = (0, 0);
    for i in 0..n {
        let p = usable[i * 7919 % usable.len()];
        let (Some(x), Some(goal)) = (
            p.sample_domain(&model, &mut rng, 500),
            p.sample_goal(&model, &mut rng, 500),
        ) else {
            continue;
        };
        let ball = p.control(&model, &x, &goal).unwrap();
        let start = hop_slip::from_ball(&params, &slip, &x, &ball);
        let sol = hop_slip::solve(
            &params,
            &slip,
            &x,
            &goal,
            p.section().height,
            &start,
            &DeadbeatOptions::default(),
        );
        solves += 1;
        if sol.residual <= 1e-6 {
            solved += 1;
        }
    }
    assert!(solves >= n / 2, "{solves} of {n} samples");
    solved as f64 / solves as f64
}

/// The ball's generation with one low energy level and forward speeds up to 1.5 m/s: three
/// speed bands of 0.5 m/s (also for the robustness tests of the banded limits).
pub(crate) fn low_and_slow() -> GenerationParams {
    GenerationParams {
        energy_levels: vec![Interval::new(0.2, 0.7)],
        forward_speed: Interval::new(0.0, 1.5),
        ..GenerationParams::default()
    }
}

#[test]
fn banded_limits_make_the_ball_goals_of_a_fast_band_slip_goals() {
    let params = Params::default();
    let slip = SlipParams::default();
    let ball = low_and_slow();
    let banded = slip_banded_generations(&params, &slip, &ball, 3, 0.01).unwrap();
    assert_eq!(banded.len(), 3);
    let inside = |a: Interval, b: Interval| a.lo >= b.lo - 1e-12 && a.hi <= b.hi + 1e-12;
    for (i, b) in banded.iter().enumerate() {
        let g = &b.generation;
        assert_eq!(g.energy_levels, ball.energy_levels);
        assert!(
            (g.forward_speed.lo - 0.5 * i as f64).abs() < 1e-12,
            "{:?}",
            g.forward_speed
        );
        assert!(inside(g.k, ball.k) && inside(g.theta, ball.theta));
        assert!(inside(g.exit_shift, ball.exit_shift), "{:?}", g.exit_shift);
        let half = 0.5 * (g.exit_shift.hi - g.exit_shift.lo);
        assert!(g.section_length >= 0.01 && g.section_length <= ball.section_length);
        assert!(g.section_length <= half.max(0.01) + 1e-12);
        assert_eq!(b.stops, i == 0);
    }
    // The fast band: its goals are SLIP goals; with the ball's limits on the same speeds, not.
    let fast = &banded[2].generation;
    let with_band = solved_fraction(fast, 24);
    assert!(with_band >= 0.9, "banded: {with_band}");
    let ball_fast = GenerationParams {
        forward_speed: fast.forward_speed,
        ..ball.clone()
    };
    let with_ball = solved_fraction(&ball_fast, 24);
    assert!(with_ball <= 0.5, "ball limits: {with_ball}");
}

/// `slip_reach_generations`: one generation per kind, `U` the checked box (mirrored for the
/// backward kinds), the kind's stance shift the box's, never widened, sections half the box's
/// shift; a bad tolerance named.
#[test]
fn reach_generations_take_the_checked_box_as_u() {
    let params = Params::default();
    let slip = SlipParams::default();
    let ball = low_and_slow();
    let checked = hop_pipeline::ReachBox::Checked { tolerance: 1e-8 };
    let reach =
        hop_pipeline::slip_reach_generations(&params, &slip, &ball, 3, 0.002, checked).unwrap();
    // Per band ff, bb, fb, bf; then fs, bs.
    assert_eq!(reach.len(), 3 * 4 + 2);
    let boxes = reach.iter().filter(|r| r.reach.is_some()).count();
    assert!(boxes >= 2, "{boxes} boxes");
    let close =
        |a: Interval, b: Interval| (a.lo - b.lo).abs() < 1e-15 && (a.hi - b.hi).abs() < 1e-15;
    for pair in reach.chunks(2) {
        let (f, b) = (&pair[0], &pair[1]);
        assert_eq!(f.kind.is_stop(), b.kind.is_stop());
        for r in pair {
            let g = &r.generation;
            assert_eq!(g.shift_sign, hop_regions::ShiftSign::Travel);
            assert_eq!(g.energy_levels, ball.energy_levels);
            let Some(j) = &r.reach else { continue };
            assert!(
                j.checked >= hop_slip::MIN_CHECKED_STEPS,
                "{:?}: {j:?}",
                r.kind
            );
            let (_, _, shift) = g.ranges(r.kind);
            assert!(
                close(shift, j.bounds.dy),
                "{:?}: {shift:?} {:?}",
                r.kind,
                j.bounds.dy
            );
            assert!(close(g.k, j.bounds.k) && close(g.theta, j.bounds.theta));
            let half = 0.5 * j.bounds.dy.width();
            assert!((g.section_length - half.clamp(0.002, ball.section_length)).abs() < 1e-15);
        }
        if let (Some(a), Some(m)) = (&f.reach, &b.reach) {
            assert!(close(m.bounds.theta, a.bounds.theta.mirrored()));
            assert!(close(m.bounds.dy, a.bounds.dy.mirrored()));
        }
    }
    for t in [f64::NAN, 0.0, -1.0] {
        let bad = hop_pipeline::ReachBox::Checked { tolerance: t };
        let e =
            hop_pipeline::slip_reach_generations(&params, &slip, &ball, 3, 0.002, bad).unwrap_err();
        assert!(e.to_string().contains("tolerance = "), "{e}");
        let bad = hop_pipeline::ReachBox::Unchecked { scale: t };
        let e =
            hop_pipeline::slip_reach_generations(&params, &slip, &ball, 3, 0.002, bad).unwrap_err();
        assert!(e.to_string().contains("scale = "), "{e}");
    }
    // Unchecked at scale 1: every generation with a checked box has one, as wide or wider.
    let unchecked = hop_pipeline::ReachBox::Unchecked { scale: 1.0 };
    let wide =
        hop_pipeline::slip_reach_generations(&params, &slip, &ball, 3, 0.002, unchecked).unwrap();
    assert_eq!(wide.len(), reach.len());
    for (c, u) in reach.iter().zip(&wide) {
        assert_eq!(c.kind, u.kind);
        if let Some(cb) = &c.reach {
            let ub = u
                .reach
                .as_ref()
                .expect("an unchecked box where a checked one passed");
            assert_eq!(ub.checked, 0);
            assert!(ub.bounds.dy.width() >= cb.bounds.dy.width() - 1e-15);
            assert!(ub.bounds.k.width() >= cb.bounds.k.width() - 1e-15);
        }
    }
}
