//! The SLIP hop table: per hop of a SLIP run, the goal apex, where the SLIP got, the deadbeat's
//! residual, the SLIP controls and where the foot landed against the policy's section.

use std::fmt::Write as _;

use hop_dynamics::{Interval, Real};
use hop_regions::Policy;
use hop_sim::Run;

/// One SLIP hop of a run, as numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipHopRow {
    /// Hop index (0 for the first bounce).
    pub hop: usize,
    /// Name of the selected policy, when one was.
    pub policy: Option<String>,
    /// `max |X_{n+1} - G_s|` over `(y, z, yd)`, when the hop reached its next apex.
    pub miss: Option<Real>,
    /// The gait controller's deadbeat residual on flat ground.
    pub residual: Option<Real>,
    /// Its iterations.
    pub iterations: Option<usize>,
    /// Applied touchdown angle, rad; compression and decompression stiffness, N/m.
    pub control: Option<[Real; 3]>,
    /// Foot position `y_f`, m.
    pub foot: Option<Real>,
    /// How far the foot landed outside the policy's section (0 inside), m.
    pub outside_section: Option<Real>,
    /// Foot minus body `y` at touchdown, m (`l0 sin phi`).
    pub foot_ahead: Option<Real>,
    /// Stance duration, s.
    pub stance: Option<Real>,
    /// A recovery hop of the gait controller (`hop_sim::SlipCommand::recovery`).
    pub recovery: bool,
}

/// The rows of a SLIP run (empty for a ball run), its policy ids those of `policies`.
pub fn slip_hop_rows(run: &Run, policies: &[Policy]) -> Vec<SlipHopRow> {
    slip_hop_rows_by(run, |_, id| {
        policies
            .get(id)
            .map(|p| (p.name().to_string(), p.section().span()))
    })
}

/// [`slip_hop_rows`] with the selected policy's name and section span at each apex looked up by
/// `selected(apex index, id)` (a mapping run renumbers its policies at every repair, so it
/// answers from its own record).
pub fn slip_hop_rows_by(
    run: &Run,
    selected: impl Fn(usize, usize) -> Option<(String, Interval)>,
) -> Vec<SlipHopRow> {
    let mut rows = Vec::new();
    for (i, record) in run.apexes.iter().enumerate() {
        let Some(slip) = &record.slip else {
            continue;
        };
        let command = record.command;
        let policy = command
            .and_then(|c| c.policy)
            .and_then(|id| selected(i, id));
        let next = run.apexes.get(i + 1).filter(|_| record.liftoff.is_some());
        let miss = match (command.and_then(|c| c.goal), next) {
            (Some(goal), Some(n)) => Some(n.state.max_abs_diff(&goal)),
            _ => None,
        };
        let landed = record.touchdown.is_some();
        let outside = policy
            .as_ref()
            .filter(|_| landed)
            .map(|(_, s)| (s.lo - slip.foot.x).max(slip.foot.x - s.hi).max(0.0));
        rows.push(SlipHopRow {
            hop: i,
            policy: policy.map(|(name, _)| name),
            miss,
            // A recovery hop without a goal point has no residual (NaN).
            residual: command
                .and_then(|c| c.slip)
                .map(|s| s.residual)
                .filter(|r| !r.is_nan()),
            iterations: command.and_then(|c| c.slip).map(|s| s.iterations),
            control: Some([
                slip.control.touchdown_angle,
                slip.control.compression,
                slip.control.decompression,
            ]),
            foot: landed.then_some(slip.foot.x),
            outside_section: outside,
            foot_ahead: record.touchdown.map(|b| slip.foot.x - b.x),
            stance: landed.then_some(slip.stance_duration),
            recovery: command.and_then(|c| c.slip).is_some_and(|s| s.recovery),
        });
    }
    rows
}

fn opt(x: Option<Real>, digits: usize) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.digits$}"))
}

fn sci(x: Option<Real>) -> String {
    x.map_or("-".to_string(), |v| format!("{v:.1e}"))
}

/// The SLIP hop table as text (empty for a ball run); a recovery hop's policy is marked `*`
/// (`recovery` when no policy was selected).
pub fn slip_hop_table(run: &Run, policies: &[Policy]) -> String {
    slip_hop_table_of(&slip_hop_rows(run, policies))
}

/// The table of `rows` ([`slip_hop_table`]).
pub fn slip_hop_table_of(rows: &[SlipHopRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:>3} {:<10} {:>8} {:>8} {:>4} {:>7} {:>6} {:>6} {:>7} {:>7} {:>7} {:>6}",
        "hop",
        "policy",
        "miss",
        "resid",
        "it",
        "phi",
        "K_c",
        "K_d",
        "foot y",
        "outside",
        "ahead",
        "stance"
    );
    for r in rows {
        let [phi, kc, kd] = r.control.unwrap_or([Real::NAN; 3]);
        let _ = writeln!(
            out,
            "{:>3} {:<10} {:>8} {:>8} {:>4} {:>7.3} {:>6.0} {:>6.0} {:>7} {:>7} {:>7} {:>6}",
            r.hop,
            match (&r.policy, r.recovery) {
                (Some(name), true) => format!("{name}*"),
                (Some(name), false) => name.clone(),
                (None, true) => "recovery".to_string(),
                (None, false) => "-".to_string(),
            },
            sci(r.miss),
            sci(r.residual),
            r.iterations.map_or("-".to_string(), |n| n.to_string()),
            phi,
            kc,
            kd,
            opt(r.foot, 3),
            opt(r.outside_section, 3),
            opt(r.foot_ahead, 3),
            r.stance
                .map_or("-".to_string(), |t| format!("{:.0}ms", t * 1e3)),
        );
    }
    if rows.iter().any(|r| r.recovery) {
        let _ = writeln!(
            out,
            "  * recovery hop: the next apex aimed into a domain of the plan, not at G_s"
        );
    }
    out
}
