//! Policy generation: counts, names, sections.

use crate::common::*;
use hop_regions::{GenerationParams, Kind, generate};

#[test]
fn six_kinds_times_the_levels_per_section() {
    let terrain = hop_terrain::Terrain::new(&[ground(0.0, 10.0, 0.0)]).unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    let per_section = 6 * GenerationParams::default().energy_levels.len();
    assert_eq!(g.sections.len(), 40);
    assert_eq!(g.policies.len(), 40 * per_section);
    for (i, p) in g.policies.iter().enumerate() {
        assert_eq!(p.id(), i);
    }
    let p = &g.policies[17 * per_section + 2];
    assert_eq!(p.name(), "s17.ff.e2");
    assert_eq!(p.kind(), Kind::Ff);
    assert!(g.skipped.is_empty());
}

#[test]
fn every_piece_is_cut_into_equal_sections_whatever_its_length() {
    let terrain =
        hop_terrain::Terrain::new(&[ground(0.0, 0.2, 0.0), ground(0.2, 1.3, 0.3)]).unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    // 0.2 m: one section; 1.1 m: ceil(4.4) = 5 sections of 0.22 m.
    assert_eq!(g.sections.len(), 6);
    assert!(g.skipped.is_empty(), "{:?}", g.skipped);
    assert_eq!((g.sections[0].start, g.sections[0].end), (0.0, 0.2));
    for pair in g.sections.windows(2) {
        assert_eq!(pair[0].end, pair[1].start, "sections leave a gap");
    }
    for s in &g.sections[1..] {
        assert!((s.end - s.start - 0.22).abs() < 1e-12, "{s:?}");
        assert!((s.height - 0.3).abs() < 1e-12);
    }
    assert_eq!(g.sections[5].end, 1.3);
}

/// A 2.7 m piece (not a multiple of the 0.25 m section length) between two others: every safely
/// landing apex state over it, apex 0.05 to 3.5 m above it and speeds to 2.5 m/s, lies in some
/// domain. The paper's fixed sections left 0.2 m of it, and its envelope apex heights below
/// 0.2 m and above 3 m, without any policy.
#[test]
fn a_piece_of_2_7_m_is_covered_everywhere() {
    use hop_regions::{CoverageGrid, GlobalDomain, safe_landing_coverage};
    let terrain = hop_terrain::Terrain::new(&[
        ground(0.0, 1.0, 0.2),
        ground(1.0, 3.7, 0.0),
        ground(3.7, 4.5, 0.5),
    ])
    .unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    let grid = CoverageGrid {
        speeds: vec![-2.5, -1.3, 0.0, 0.7, 2.5],
        height_step: 0.05,
        touchdown_step: 0.02,
        ..CoverageGrid::default()
    };
    let coverage = safe_landing_coverage(&m, &g.policies, &GlobalDomain::all(&g.policies), &grid);
    for c in &coverage {
        assert!(c.safe > 0);
        assert_eq!(c.covered, c.safe, "speed {}: {c:?}", c.speed);
    }
}

/// The last section before a step up has forward goals: its stance shift may point backward
/// (`ShiftSign::Needed`, the default). With the paper's convention it has none.
#[test]
fn the_section_before_a_step_up_has_a_forward_exit() {
    use hop_regions::ShiftSign;
    use rand::SeedableRng;
    let terrain =
        hop_terrain::Terrain::new(&[ground(0.0, 2.0, 0.0), ground(2.0, 4.0, 0.3)]).unwrap();
    let m = model(&terrain);
    let last_before_step = |params: &GenerationParams| -> Vec<hop_regions::Policy> {
        generate(&m, params)
            .unwrap()
            .policies
            .into_iter()
            .filter(|p| p.section().end == 2.0 && p.kind() == Kind::Ff)
            .collect()
    };
    let travel = GenerationParams {
        shift_sign: ShiftSign::Travel,
        ..GenerationParams::default()
    };
    assert!(
        last_before_step(&travel)
            .iter()
            .all(|p| p.goal_box().is_none())
    );
    let needed = last_before_step(&GenerationParams::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let with_goals: Vec<_> = needed
        .iter()
        .filter_map(|p| p.sample_goal(&m, &mut rng, 200_000).map(|x| (p, x)))
        .collect();
    assert!(
        with_goals.len() >= 3,
        "forward goals of {} of {} levels",
        with_goals.len(),
        needed.len()
    );
    for (p, x) in with_goals {
        assert!(x.yd > 0.0 && p.goal_contains(&m, &x));
        assert!(
            p.controls().dy.lo < 0.0,
            "{}: {:?}",
            p.name(),
            p.controls().dy
        );
    }
}

#[test]
fn kinds_have_the_paper_ranges() {
    let p = GenerationParams::default();
    let (i, o, dy) = p.ranges(Kind::Fb);
    assert_eq!(
        (i.lo, i.hi, o.lo, o.hi, dy.lo, dy.hi),
        (0.0, 2.5, -2.5, 0.0, -0.5, 0.0)
    );
    let (i, o, dy) = p.ranges(Kind::Bs);
    assert_eq!(
        (i.lo, i.hi, o.lo, o.hi, dy.lo, dy.hi),
        (-0.5, 0.0, -0.5, 0.5, -0.25, 0.25)
    );
}

#[test]
fn invalid_parameters_are_rejected() {
    let terrain = hop_terrain::Terrain::new(&[ground(0.0, 1.0, 0.0)]).unwrap();
    let m = model(&terrain);
    let mut p = GenerationParams::default();
    p.k.lo = 3.0;
    let e = generate(&m, &p).unwrap_err();
    assert!(e.to_string().contains("`k`"), "{e}");
    let p = GenerationParams {
        section_length: 0.0,
        ..Default::default()
    };
    assert!(
        generate(&m, &p)
            .unwrap_err()
            .to_string()
            .contains("section_length")
    );
}

#[test]
fn neighbouring_energy_levels_overlap() {
    // Goals of level i reach domains of levels i-1 and i+1 (otherwise no energy change).
    let terrain = hop_terrain::Terrain::new(&[ground(0.0, 4.0, 0.0)]).unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    let levels = GenerationParams::default().energy_levels.len();
    for w in GenerationParams::default().energy_levels.windows(2) {
        assert!(w[0].overlaps(&w[1]));
    }
    for p in g
        .policies
        .iter()
        .filter(|p| p.section().index == 8 && p.kind() == Kind::Ff)
    {
        let gb = p.goal_box().unwrap();
        for q in g
            .policies
            .iter()
            .filter(|q| q.section().index == 10 && q.kind() == Kind::Ff)
        {
            if q.level().abs_diff(p.level()) <= 1 && q.level() < levels {
                let db = q.domain_box().unwrap();
                assert!(gb.z.overlaps(&db.z), "{} -> {}", p.name(), q.name());
            }
        }
    }
}

#[test]
fn a_tiny_section_length_is_refused_not_allocated() {
    let terrain = hop_terrain::Terrain::new(&[ground(0.0, 10.0, 0.0)]).unwrap();
    let m = model(&terrain);
    let p = GenerationParams {
        section_length: 1e-9,
        ..Default::default()
    };
    let e = generate(&m, &p).unwrap_err();
    assert!(
        e.to_string().contains("too many") || e.to_string().contains("more than the limit"),
        "{e}"
    );
}

/// Generation in parallel gives the same policies, in the same order, on one thread as on three.
#[cfg(feature = "parallel")]
#[test]
fn generation_does_not_depend_on_the_thread_count() {
    let model = hop_regions::Model::new(
        hop_dynamics::Params::default(),
        &hop_fixtures::paper_terrain(),
    );
    let params = hop_regions::GenerationParams::default();
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| hop_regions::generate(&model, &params).unwrap())
    };
    let (one, three) = (on(1), on(3));
    assert_eq!(one.policies.len(), 1440);
    assert_eq!(one, three);
}
