//! Policy generation from a terrain map (the paper's Section IV-B).
//!
//! Every ground piece of the sensed map, of length `L`, is cut into `n = ceil(L / l_g)` equal
//! sections of length `L / n <= l_g` (variable-length sections, the paper's future work), so that
//! every foothold is covered whatever the piece's length. Each section gets the six kinds times
//! every energy level.

use hop_dynamics::{ControlBounds, Interval, Real};
use hop_terrain::Surface;

use crate::params::{GenerationParams, Kind, ShiftSign};
use crate::policy::{DescentChecks, Envelope, Model, Policy, PolicySpec, Section};
use crate::{Error, Result};

/// The largest number of policies [`generate`] makes (a guard against a tiny section length).
pub const MAX_POLICIES: usize = 1_000_000;

/// Why (part of) a ground piece got no section.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// Index of the ground piece.
    pub piece: usize,
    /// The stretch without policies, `[start, end]`.
    pub span: Interval,
    /// Human-readable reason.
    pub reason: String,
}

/// The generated policies and the stretches of ground left without any.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The foothold sections, in order.
    pub sections: Vec<Section>,
    /// The policies, `id` = index; per section the kinds in [`Kind::ALL`] order, then the levels.
    pub policies: Vec<Policy>,
    /// Ground stretches left without policies.
    pub skipped: Vec<Skipped>,
}

impl GenerationParams {
    /// Checks the parameters; the error names the field and the value.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |field: &'static str, value: String| Err(Error::InvalidParameter { field, value });
        if !(self.section_length.is_finite() && self.section_length > 0.0) {
            return bad("section_length", self.section_length.to_string());
        }
        if !(self.stop_speed.is_finite() && self.stop_speed >= 0.0) {
            return bad("stop_speed", self.stop_speed.to_string());
        }
        let intervals = [
            ("forward_speed", self.forward_speed),
            ("apex_height", self.apex_height),
            ("k", self.k),
            ("theta", self.theta),
            ("exit_shift", self.exit_shift),
            ("stop_shift", self.stop_shift),
        ];
        for (field, i) in intervals {
            if !(i.lo.is_finite() && i.hi.is_finite() && i.lo <= i.hi) {
                return bad(field, format!("[{}, {}]", i.lo, i.hi));
            }
        }
        if !(self.k.lo > 0.0) {
            return bad("k", format!("[{}, {}]", self.k.lo, self.k.hi));
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        if self.theta.lo < -half_pi || self.theta.hi > half_pi {
            return bad("theta", format!("[{}, {}]", self.theta.lo, self.theta.hi));
        }
        if !(self.apex_height.lo >= 0.0) {
            return bad(
                "apex_height",
                format!("[{}, {}]", self.apex_height.lo, self.apex_height.hi),
            );
        }
        if self.energy_levels.is_empty() {
            return bad("energy_levels", "[]".to_string());
        }
        for e in &self.energy_levels {
            if !(e.lo.is_finite() && e.hi.is_finite() && 0.0 <= e.lo && e.lo <= e.hi) {
                return bad("energy_levels", format!("[{}, {}]", e.lo, e.hi));
            }
        }
        Ok(())
    }

    /// The number of sections of a ground piece of length `length`: `ceil(length / l_g)` (at
    /// least 1), with a relative slack of `1e-9` so that `1.0 / 0.25` gives 4.
    pub fn section_count(&self, length: Real) -> usize {
        let ratio = length / self.section_length;
        if !(ratio.is_finite() && ratio > 0.0) {
            return 0;
        }
        ((ratio * (1.0 - 1e-9)).ceil() as usize).max(1)
    }

    /// Incoming speed range, outgoing speed range and stance-shift range of a kind, with the
    /// stance shift signed by the direction of travel (the paper's convention).
    pub fn ranges(&self, kind: Kind) -> (Interval, Interval, Interval) {
        self.ranges_with(kind, self.shift_sign == ShiftSign::Either)
    }

    /// As [`GenerationParams::ranges`]; with `either_sign` the leaving kinds' stance shift is the
    /// hull of `exit_shift` and its mirror.
    pub fn ranges_with(&self, kind: Kind, either_sign: bool) -> (Interval, Interval, Interval) {
        let fwd = self.forward_speed;
        let back = fwd.mirrored();
        let mirror = self.exit_shift.mirrored();
        let both = self.exit_shift.hull(&mirror);
        let (exit_fwd, exit_back) = if either_sign {
            (both, both)
        } else {
            (self.exit_shift, mirror)
        };
        let eps = self.stop_speed;
        let stop = Interval::new(-eps, eps);
        match kind {
            Kind::Ff => (fwd, fwd, exit_fwd),
            Kind::Bb => (back, back, exit_back),
            Kind::Fb => (fwd, back, exit_back),
            Kind::Bf => (back, fwd, exit_fwd),
            Kind::Fs => (Interval::new(0.0, eps), stop, self.stop_shift),
            Kind::Bs => (Interval::new(-eps, 0.0), stop, self.stop_shift),
        }
    }
    /// The envelope [`generate`] gives every policy: speeds within the fastest of
    /// `forward_speed` and `stop_speed`, energies within the hull of the energy levels.
    pub fn envelope(&self) -> Envelope {
        let fastest = self
            .forward_speed
            .hi
            .abs()
            .max(self.forward_speed.lo.abs())
            .max(self.stop_speed);
        let mut levels = self.energy_levels.iter();
        let first = levels.next().copied().unwrap_or(Interval::new(0.0, 0.0));
        let energy = levels.fold(first, |a, b| a.hull(b));
        Envelope {
            speed: Interval::new(-fastest, fastest),
            energy,
        }
    }

    /// The specification of the policy of `section`, `kind` and energy `level` under `id`, with
    /// the stance shift of [`GenerationParams::ranges_with`] (`either_sign`). `level` indexes
    /// `energy_levels` (out of range: the envelope's energy).
    pub fn policy_spec(
        &self,
        envelope: Envelope,
        id: usize,
        section: Section,
        kind: Kind,
        level: usize,
        either_sign: bool,
    ) -> PolicySpec {
        let (speed_in, speed_out, dy) = self.ranges_with(kind, either_sign);
        PolicySpec {
            id,
            section,
            kind,
            level,
            speed_in,
            speed_out,
            energy: self
                .energy_levels
                .get(level)
                .copied()
                .unwrap_or(envelope.energy),
            min_height: self.apex_height.lo,
            controls: ControlBounds {
                k: self.k,
                theta: self.theta,
                dy,
            },
            envelope,
        }
    }

    /// Whether the policy of `kind` is widened to either stance-shift sign when its
    /// travel-signed one has no goal (`shift_sign: Needed`, a leaving kind).
    pub fn may_widen(&self, kind: Kind) -> bool {
        self.shift_sign == ShiftSign::Needed && !kind.is_stop()
    }

    /// The policy [`generate`] makes for `section`, `kind` and energy `level` under `id`: the
    /// travel-signed stance shift (either sign with `shift_sign: Either`), widened to either sign
    /// where the travel-signed one leaves no goal (a wall ahead) and the widened one has one
    /// (`shift_sign: Needed`). `level` must index `energy_levels`.
    pub fn policy(
        &self,
        model: &Model,
        envelope: Envelope,
        id: usize,
        section: Section,
        kind: Kind,
        level: usize,
    ) -> Policy {
        let mut checks = DescentChecks::default();
        self.policy_sharing(model, envelope, id, section, kind, level, &mut checks)
    }

    /// [`GenerationParams::policy`], sharing the descent checks of the policies of `model` made
    /// before ([`DescentChecks`]: the kinds of a section that enter the same way make the same
    /// one). The same policy, bit for bit.
    #[allow(clippy::too_many_arguments)]
    pub fn policy_sharing(
        &self,
        model: &Model,
        envelope: Envelope,
        id: usize,
        section: Section,
        kind: Kind,
        level: usize,
        checks: &mut DescentChecks,
    ) -> Policy {
        let either = self.shift_sign == ShiftSign::Either;
        let policy = Policy::new_sharing(
            model,
            self.policy_spec(envelope, id, section, kind, level, either),
            checks,
        );
        if self.may_widen(kind) && policy.goal_box().is_none() {
            let widened = Policy::new_sharing(
                model,
                self.policy_spec(envelope, id, section, kind, level, true),
                checks,
            );
            if widened.goal_box().is_some() {
                return widened;
            }
        }
        policy
    }
}

/// Cuts the model's ground into sections: `ceil(L / l_g)` equal ones per ground piece of length
/// `L` (see [`GenerationParams::section_count`]). Nothing is skipped; the list of skipped
/// stretches stays for pieces that cannot be cut (none of a valid terrain).
pub fn sections(model: &Model, params: &GenerationParams) -> (Vec<Section>, Vec<Skipped>) {
    let mut sections = Vec::new();
    let mut skipped = Vec::new();
    let pieces = model.ground().pieces();
    let same_ground = |i: usize, j: usize| {
        pieces[j].surface == Surface::Ground && pieces[j].height == pieces[i].height
    };
    for (piece_index, piece) in pieces.iter().enumerate() {
        if piece.surface != Surface::Ground {
            continue;
        }
        let length = piece.length();
        let count = params.section_count(length);
        if count == 0 {
            skipped.push(Skipped {
                piece: piece_index,
                span: Interval::new(piece.start, piece.end),
                reason: format!("ground piece {length} m long cannot be cut into sections"),
            });
            continue;
        }
        // The flat ground around the piece: neighbours of the same height join it.
        let mut first = piece_index;
        while first > 0 && same_ground(piece_index, first - 1) {
            first -= 1;
        }
        let mut last = piece_index;
        while last + 1 < pieces.len() && same_ground(piece_index, last + 1) {
            last += 1;
        }
        let ground = Interval::new(pieces[first].start, pieces[last].end);
        let span = Interval::new(piece.start, piece.end);
        for c in 0..count {
            // Ends from the piece's ends, so that neighbouring sections share them exactly.
            let start = span.lerp(c as Real / count as Real);
            let end = if c + 1 == count {
                piece.end
            } else {
                span.lerp((c + 1) as Real / count as Real)
            };
            sections.push(Section {
                index: sections.len(),
                piece: piece_index,
                start,
                end,
                height: piece.height,
                ground,
            });
        }
    }
    (sections, skipped)
}

/// Generates every policy of the map: per section, the six kinds times the energy levels.
pub fn generate(model: &Model, params: &GenerationParams) -> Result<Generated> {
    params.validate()?;
    let ground: Real = model
        .ground()
        .pieces()
        .iter()
        .filter(|p| p.surface == Surface::Ground)
        .map(|p| p.length())
        .sum();
    let pieces = model
        .ground()
        .pieces()
        .iter()
        .filter(|p| p.surface == Surface::Ground)
        .count();
    let estimate = (ground / params.section_length + pieces as Real)
        * (Kind::ALL.len() * params.energy_levels.len()) as Real;
    if !(estimate <= MAX_POLICIES as Real) {
        return Err(Error::TooManyPolicies {
            estimate,
            limit: MAX_POLICIES,
        });
    }
    let (sections, skipped) = sections(model, params);
    let envelope = params.envelope();
    // Per section the kinds, then the levels; ids in that order. Each policy depends only on
    // its own specification, so the sections are generated in parallel (behind `parallel`) and
    // collected in order: the same table whatever the thread count.
    let levels = params.energy_levels.len();
    let per_section = Kind::ALL.len() * levels;
    let of_section = |(index, section): (usize, &Section)| -> Vec<Policy> {
        let mut out = Vec::with_capacity(per_section);
        let mut checks = DescentChecks::default();
        for kind in Kind::ALL {
            for level in 0..levels {
                let id = index * per_section + out.len();
                out.push(params.policy_sharing(
                    model,
                    envelope,
                    id,
                    *section,
                    kind,
                    level,
                    &mut checks,
                ));
            }
        }
        out
    };
    #[cfg(feature = "parallel")]
    let policies: Vec<Policy> = {
        use rayon::prelude::*;
        let chunks: Vec<Vec<Policy>> = sections.par_iter().enumerate().map(of_section).collect();
        chunks.into_iter().flatten().collect()
    };
    #[cfg(not(feature = "parallel"))]
    let policies: Vec<Policy> = sections.iter().enumerate().flat_map(of_section).collect();
    Ok(Generated {
        sections,
        policies,
        skipped,
    })
}

/// A checksum of the policies' ids, exactness flags and the bits of their domain and goal boxes
/// ([`hop_dynamics::math::bits_checksum`]): equal for two generations that agree bit for bit.
pub fn policies_checksum(policies: &[Policy]) -> u64 {
    hop_dynamics::math::bits_checksum(policies.iter().flat_map(|p| {
        let boxes = [p.domain_box(), p.goal_box()]
            .into_iter()
            .flatten()
            .flat_map(|b| [b.y, b.z, b.yd])
            .flat_map(|i| [i.lo.to_bits(), i.hi.to_bits()]);
        [p.id() as u64, u64::from(p.goal_is_exact())]
            .into_iter()
            .chain(boxes)
            .collect::<Vec<u64>>()
    }))
}
