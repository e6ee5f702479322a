//! Terrains and helpers shared by the tests.

use hop_dynamics::{Apex, Params};
use hop_regions::{Generated, GenerationParams, Model, Policy, generate};
use hop_terrain::{PieceSpec, Terrain};

pub use hop_fixtures::{ground, hole};

/// A named test terrain and the section (by its left end) whose policies the tests look at.
pub struct Case {
    pub name: &'static str,
    pub terrain: Terrain,
    /// Left ends of the sections to test.
    pub section_starts: Vec<f64>,
}

/// Flat ground, steps up and down, a hole, a tall wall.
pub fn cases() -> Vec<Case> {
    let t = |pieces: &[PieceSpec]| Terrain::new(pieces).unwrap();
    vec![
        Case {
            name: "flat",
            terrain: t(&[ground(0.0, 4.0, 0.0)]),
            section_starts: vec![2.0],
        },
        Case {
            name: "step_up_down",
            terrain: t(&[
                ground(0.0, 2.0, 0.0),
                ground(2.0, 3.0, 0.4),
                ground(3.0, 5.0, -0.2),
            ]),
            // First section after the step up, first after the step down (wall behind it).
            section_starts: vec![2.0, 3.0],
        },
        Case {
            name: "hole",
            terrain: t(&[
                ground(0.0, 2.0, 0.0),
                hole(2.0, 2.75, -1.0),
                ground(2.75, 5.0, 0.0),
            ]),
            section_starts: vec![1.75, 2.75],
        },
        Case {
            name: "tall_wall",
            terrain: t(&[
                ground(0.0, 2.0, 0.0),
                ground(2.0, 2.5, 1.2),
                ground(2.5, 5.0, 0.0),
            ]),
            // Right before the wall and right after it.
            section_starts: vec![1.75, 2.5],
        },
    ]
}

pub fn model(terrain: &Terrain) -> Model {
    Model::new(Params::default(), terrain)
}

pub fn generated(model: &Model) -> Generated {
    generate(model, &GenerationParams::default()).unwrap()
}

/// The policies of the case's chosen sections.
pub fn chosen<'a>(case: &Case, generated: &'a Generated) -> Vec<&'a Policy> {
    generated
        .policies
        .iter()
        .filter(|p| {
            case.section_starts
                .iter()
                .any(|s| (p.section().start - s).abs() < 1e-9)
        })
        .collect()
}

/// Independent ground truth of `x in D`: the ranges of the definition, then the exact first
/// contact of the ballistic descent with the virtual terrain is the top of the section.
pub fn truly_in_domain(model: &Model, p: &Policy, x: &Apex) -> bool {
    let g = model.gravity();
    let h = x.z - p.surface_height();
    let equivalent = h + x.yd * x.yd / (2.0 * g);
    if !(p.speed_in().contains(x.yd) && h >= p.min_height() && p.energy().contains(equivalent)) {
        return false;
    }
    let contact = model.surface().first_contact(x.y, x.z, x.yd, g);
    matches!(contact.kind, hop_terrain::ContactKind::Ground(_))
        && (contact.point.y - p.surface_height()).abs() < 1e-12
        && p.section().span().contains(contact.point.x)
}

/// `f` of every item, on two worker threads over an atomic job counter (the machine has two
/// cores; an expensive item does not hold up a whole chunk): `(index, result)` pairs, in no
/// particular order.
pub fn on_two_workers<T: Sync, R: Send>(
    items: &[T],
    f: impl Fn(&T) -> R + Sync,
) -> Vec<(usize, R)> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break out };
                        out.push((i, f(item)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect()
    })
}
