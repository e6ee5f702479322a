//! The global domain (a union of domains) and its coverage of the states that land safely.
//!
//! A state `x = (y, z, yd)` *lands safely* when its ballistic descent first meets the virtual
//! terrain on the top of a ground piece. Measured by its touchdown point `y_td` and its apex height
//! `h = z - z_v` above the surface it lands on, a uniform grid in `(y_td, h)` is, for a fixed
//! speed, a uniform grid in `(y, z)` (the map `y = y_td - yd sqrt(2 h / g)` is a shear), so the
//! fraction of its points held by a union of domains is that union's share of the safe area.

use hop_dynamics::{Apex, Interval, Real};
use hop_terrain::{ContactKind, Surface};

use crate::policy::{Model, Policy};

/// A union of policy domains, indexed by section for a fast membership test.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalDomain {
    /// `(section start, section end, policy ids)`, sorted by start.
    sections: Vec<(Real, Real, Vec<usize>)>,
}

impl GlobalDomain {
    /// The union of the domains of the policies `ids` (ids into `policies`; unknown ids are
    /// ignored).
    pub fn new(policies: &[Policy], ids: impl IntoIterator<Item = usize>) -> Self {
        let mut sections: Vec<(Real, Real, Vec<usize>)> = Vec::new();
        let mut by_index: std::collections::BTreeMap<usize, usize> = Default::default();
        for id in ids {
            let Some(p) = policies.get(id) else { continue };
            let s = p.section();
            let slot = *by_index.entry(s.index).or_insert_with(|| {
                sections.push((s.start, s.end, Vec::new()));
                sections.len() - 1
            });
            sections[slot].2.push(id);
        }
        sections.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self { sections }
    }

    /// The union of all domains.
    pub fn all(policies: &[Policy]) -> Self {
        Self::new(policies, 0..policies.len())
    }

    /// The ids of the policies whose domain holds `x` could be (those of the sections holding
    /// its touchdown point on the model's virtual terrain); empty when the state does not land on
    /// ground.
    fn candidates<'a>(&'a self, model: &Model, x: &Apex) -> impl Iterator<Item = usize> + 'a {
        let contact = model
            .surface()
            .first_contact(x.y, x.z, x.yd, model.gravity());
        let touchdown_y = match contact.kind {
            ContactKind::Ground(_) => Some(contact.point.x),
            _ => None,
        };
        let first = touchdown_y.map_or(self.sections.len(), |y| {
            self.sections.partition_point(|s| s.1 < y)
        });
        self.sections[first..]
            .iter()
            .take_while(move |s| touchdown_y.is_some_and(|y| s.0 <= y))
            .flat_map(|s| s.2.iter().copied())
    }

    /// The first policy (in section order, then the order given) whose domain holds `x`.
    pub fn policy_containing(&self, model: &Model, policies: &[Policy], x: &Apex) -> Option<usize> {
        self.candidates(model, x).find(|&id| {
            policies
                .get(id)
                .is_some_and(|p| p.domain_contains(model, x))
        })
    }

    /// `x` lies in the union of the domains (exact).
    pub fn contains(&self, model: &Model, policies: &[Policy], x: &Apex) -> bool {
        self.policy_containing(model, policies, x).is_some()
    }
}

/// The grid of safely landing states a coverage report counts.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageGrid {
    /// Apex speeds, m/s (one slice each).
    pub speeds: Vec<Real>,
    /// Apex heights above the surface landed on, m (`[0.05, 3.5]`).
    pub height: Interval,
    /// Grid step of the apex height, m.
    pub height_step: Real,
    /// Grid step of the touchdown point along each ground piece, m.
    pub touchdown_step: Real,
}

impl Default for CoverageGrid {
    fn default() -> Self {
        Self {
            speeds: (-5..=5).map(|i| 0.5 * i as Real).collect(),
            height: Interval::new(0.05, 3.5),
            height_step: 0.025,
            touchdown_step: 0.01,
        }
    }
}

/// The coverage of one speed slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedCoverage {
    /// The apex speed, m/s.
    pub speed: Real,
    /// Grid states that land safely.
    pub safe: usize,
    /// Of those, the states the union holds.
    pub covered: usize,
}

impl SpeedCoverage {
    /// `covered / safe` (1 when nothing lands safely).
    pub fn fraction(&self) -> Real {
        if self.safe == 0 {
            1.0
        } else {
            self.covered as Real / self.safe as Real
        }
    }
}

/// Counts, per speed, the grid states that land safely on the model's ground and those of them
/// that `domain` holds. Grid points are cell centres: `n = ceil(length / step)` cells per piece
/// and per height range.
pub fn safe_landing_coverage(
    model: &Model,
    policies: &[Policy],
    domain: &GlobalDomain,
    grid: &CoverageGrid,
) -> Vec<SpeedCoverage> {
    let g = model.gravity();
    let surface = model.surface();
    let cells = |width: Real, step: Real| -> usize {
        if !(width > 0.0 && step > 0.0) {
            return 0;
        }
        ((width / step).ceil() as usize).clamp(1, 1_000_000)
    };
    let rows = cells(grid.height.width(), grid.height_step);
    grid.speeds
        .iter()
        .map(|&yd| {
            let mut out = SpeedCoverage {
                speed: yd,
                safe: 0,
                covered: 0,
            };
            for piece in surface.pieces() {
                if piece.surface != Surface::Ground {
                    continue;
                }
                let columns = cells(piece.length(), grid.touchdown_step);
                for c in 0..columns {
                    let touchdown_y =
                        piece.start + piece.length() * (c as Real + 0.5) / columns as Real;
                    for r in 0..rows {
                        let h = grid.height.lerp((r as Real + 0.5) / rows as Real);
                        let x = Apex::new(
                            touchdown_y - yd * (2.0 * h / g).sqrt(),
                            piece.height + h,
                            yd,
                        );
                        if !surface.arc_is_free(x.y, x.z, x.yd, piece.height, g) {
                            continue;
                        }
                        out.safe += 1;
                        if domain.contains(model, policies, &x) {
                            out.covered += 1;
                        }
                    }
                }
            }
            out
        })
        .collect()
}
