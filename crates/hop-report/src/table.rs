//! The policy table (`cargo xtask policies FILE --json OUT`) and a human summary of a generation.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use hop_dynamics::{Interval, Real};
use hop_regions::{Aabb, Generated, Policy};
use serde::{Deserialize, Serialize};

/// A JSON number: `None` (JSON `null`) for a non-finite value.
pub(crate) type Num = Option<Real>;

/// `x` as a JSON number, `None` when not finite (JSON has no NaN nor infinity).
#[inline]
pub(crate) fn num(x: Real) -> Num {
    x.is_finite().then_some(x)
}

/// `[lo, hi]` as JSON numbers.
#[inline]
pub(crate) fn range(i: Interval) -> [Num; 2] {
    [num(i.lo), num(i.hi)]
}

/// A policy's foothold section in the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionRow {
    /// Section index over the whole map.
    pub index: usize,
    /// Left end, m.
    pub y_start: Num,
    /// Right end, m.
    pub y_end: Num,
    /// Real ground height (not raised), m.
    pub height: Num,
}

/// A box `{y, z, yd}` of apex-state space, each `[lo, hi]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxRow {
    /// Range of `y`, m.
    pub y: [Num; 2],
    /// Range of `z`, m.
    pub z: [Num; 2],
    /// Range of `yd`, m/s.
    pub yd: [Num; 2],
}

impl From<Aabb> for BoxRow {
    fn from(b: Aabb) -> Self {
        Self {
            y: range(b.y),
            z: range(b.z),
            yd: range(b.yd),
        }
    }
}

/// One row of the policy table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolicyRow {
    /// Dense id (index in the policy list).
    pub id: usize,
    /// Readable name `s<section>.<kind>.e<level>`.
    pub name: String,
    /// The foothold section.
    pub section: SectionRow,
    /// Kind: `ff`, `bb`, `fb`, `bf`, `fs`, `bs`.
    pub kind: String,
    /// Energy level index.
    pub level: usize,
    /// Apex speed range of the domain `R_V`, m/s.
    pub speed_in: [Num; 2],
    /// Apex speed range of the goals, m/s.
    pub speed_out: [Num; 2],
    /// Energy range `R_E` as equivalent height above the virtual surface, m.
    pub energy: [Num; 2],
    /// Minimum apex flight height above the virtual surface, m.
    pub h_min: Num,
    /// Height of the virtual surface `z_v = z_g + l0`, m.
    pub z_v: Num,
    /// Allowed velocity gain.
    pub k: [Num; 2],
    /// Allowed surface angle, rad.
    pub theta: [Num; 2],
    /// Allowed stance shift, m.
    pub dy: [Num; 2],
    /// `true` when the feasible goal set is exact (else a sound, slightly smaller subset).
    pub goal_exact: bool,
    /// A box holding the domain; `null` when the domain is empty.
    pub domain_box: Option<BoxRow>,
    /// A box holding the feasible goal set; `null` when it is provably empty.
    pub goal_box: Option<BoxRow>,
}

impl PolicyRow {
    /// The row of one policy.
    pub fn new(p: &Policy) -> Self {
        let s = p.section();
        let u = p.controls();
        Self {
            id: p.id(),
            name: p.name().to_string(),
            section: SectionRow {
                index: s.index,
                y_start: num(s.start),
                y_end: num(s.end),
                height: num(s.height),
            },
            kind: p.kind().name().to_string(),
            level: p.level(),
            speed_in: range(p.speed_in()),
            speed_out: range(p.speed_out()),
            energy: range(p.energy()),
            h_min: num(p.min_height()),
            z_v: num(p.surface_height()),
            k: range(u.k),
            theta: range(u.theta),
            dy: range(u.dy),
            goal_exact: p.goal_is_exact(),
            domain_box: p.domain_box().map(BoxRow::from),
            goal_box: p.goal_box().map(BoxRow::from),
        }
    }
}

/// The typed rows of the policy table, in the given order.
pub fn policy_rows(policies: &[Policy]) -> Vec<PolicyRow> {
    policies.iter().map(PolicyRow::new).collect()
}

/// The policy table as JSON: an array of [`PolicyRow`] objects.
pub fn policy_table(policies: &[Policy]) -> serde_json::Value {
    serde_json::to_value(policy_rows(policies)).unwrap_or(serde_json::Value::Null)
}

/// A short human-readable summary of a generation: counts per kind and level, the sections
/// (grouped by ground piece) and the stretches of ground left without policies.
pub fn policy_summary(generated: &Generated) -> String {
    let policies = &generated.policies;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} policies over {} sections",
        policies.len(),
        generated.sections.len()
    );

    let mut kinds: BTreeMap<hop_regions::Kind, usize> = BTreeMap::new();
    let mut levels: BTreeMap<usize, (usize, Interval)> = BTreeMap::new();
    for p in policies {
        *kinds.entry(p.kind()).or_default() += 1;
        levels.entry(p.level()).or_insert((0, p.energy())).0 += 1;
    }
    let kinds: Vec<String> = kinds
        .iter()
        .map(|(k, n)| format!("{} {n}", k.name()))
        .collect();
    let _ = writeln!(out, "  by kind:  {}", kinds.join(", "));
    let levels: Vec<String> = levels
        .iter()
        .map(|(l, (n, e))| format!("e{l} {n} (H {:.2}-{:.2} m)", e.lo, e.hi))
        .collect();
    let _ = writeln!(out, "  by level: {}", levels.join(", "));

    let empty_domains = policies.iter().filter(|p| p.domain_box().is_none()).count();
    let empty_goals = policies.iter().filter(|p| p.goal_box().is_none()).count();
    let inexact = policies.iter().filter(|p| !p.goal_is_exact()).count();
    let _ = writeln!(
        out,
        "  empty domains: {empty_domains}, empty goal sets: {empty_goals}, conservative goal sets: {inexact}"
    );

    // Sections grouped by ground piece.
    let _ = writeln!(out, "sections:");
    let mut i = 0;
    let sections = &generated.sections;
    while i < sections.len() {
        let first = &sections[i];
        let mut j = i;
        while j + 1 < sections.len() && sections[j + 1].piece == first.piece {
            j += 1;
        }
        let last = &sections[j];
        let _ = writeln!(
            out,
            "  s{}-s{}  piece {:>3}  y [{:.3}, {:.3}] m  ground {:.3} m  ({} sections)",
            first.index,
            last.index,
            first.piece,
            first.start,
            last.end,
            first.height,
            j - i + 1
        );
        i = j + 1;
    }
    if generated.skipped.is_empty() {
        let _ = writeln!(out, "skipped: none");
    } else {
        let _ = writeln!(out, "skipped: {} stretches", generated.skipped.len());
        for s in &generated.skipped {
            let _ = writeln!(
                out,
                "  piece {:>3}  y [{:.3}, {:.3}] m: {}",
                s.piece, s.span.lo, s.span.hi, s.reason
            );
        }
    }
    out
}
