//! Policy generation: counts, names, sections.

use crate::common::*;
use hop_regions::{GenerationParams, Kind, generate};

#[test]
fn twenty_four_policies_per_section() {
    let terrain = hop_terrain::Terrain::new(&[ground(0.0, 10.0, 0.0)]).unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    assert_eq!(g.sections.len(), 40);
    assert_eq!(g.policies.len(), 960);
    for (i, p) in g.policies.iter().enumerate() {
        assert_eq!(p.id(), i);
    }
    let p = &g.policies[17 * 24 + 2];
    assert_eq!(p.name(), "s17.ff.e2");
    assert_eq!(p.kind(), Kind::Ff);
    assert!(g.skipped.is_empty());
}

#[test]
fn short_pieces_and_remainders_are_reported() {
    let terrain =
        hop_terrain::Terrain::new(&[ground(0.0, 0.2, 0.0), ground(0.2, 1.3, 0.3)]).unwrap();
    let m = model(&terrain);
    let g = generated(&m);
    assert_eq!(g.sections.len(), 4);
    // Centred: remainder 0.1 m split at both ends.
    assert!(
        (g.sections[0].start - 0.25).abs() < 1e-12,
        "{:?}",
        g.sections[0]
    );
    assert!((g.sections[0].height - 0.3).abs() < 1e-12);
    assert_eq!(g.skipped.len(), 3);
    assert!(g.skipped[0].reason.contains("shorter"));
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
