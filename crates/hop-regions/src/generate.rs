//! Policy generation from a terrain map (the paper's Section IV-B).
//!
//! Every ground piece of the sensed map is cut into sections of length `l_g`, laid side by side and
//! centred on the piece (a remainder shorter than `l_g` is split between the two ends and left
//! without policies). Each section gets the six kinds times every energy level.

use hop_dynamics::{ControlBounds, Interval, Real};
use hop_terrain::Surface;

use crate::params::{GenerationParams, Kind};
use crate::policy::{Envelope, Model, Policy, PolicySpec, Section};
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

    /// Incoming speed range, outgoing speed range and stance-shift range of a kind.
    pub fn ranges(&self, kind: Kind) -> (Interval, Interval, Interval) {
        let fwd = self.forward_speed;
        let back = Interval::new(-fwd.hi, -fwd.lo);
        let exit_fwd = self.exit_shift;
        let exit_back = Interval::new(-exit_fwd.hi, -exit_fwd.lo);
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
}

/// Cuts the model's ground into sections of `params.section_length`.
pub fn sections(model: &Model, params: &GenerationParams) -> (Vec<Section>, Vec<Skipped>) {
    let l_g = params.section_length;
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
        // Tolerate round-off: 1.0 / 0.25 must give 4 sections.
        let count = ((length / l_g) + 1e-9).floor() as usize;
        if count == 0 {
            skipped.push(Skipped {
                piece: piece_index,
                span: Interval::new(piece.start, piece.end),
                reason: format!(
                    "ground piece {length:.3} m long is shorter than a section ({l_g} m)"
                ),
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
        let margin = 0.5 * (length - count as Real * l_g).max(0.0);
        if margin > 1e-9 {
            let reason = format!("remainder of {:.3} m split between both ends", 2.0 * margin);
            skipped.push(Skipped {
                piece: piece_index,
                span: Interval::new(piece.start, piece.start + margin),
                reason: reason.clone(),
            });
            skipped.push(Skipped {
                piece: piece_index,
                span: Interval::new(piece.end - margin, piece.end),
                reason,
            });
        }
        for c in 0..count {
            let start = piece.start + margin + c as Real * l_g;
            sections.push(Section {
                index: sections.len(),
                piece: piece_index,
                start,
                end: start + l_g,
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
    let estimate =
        ground / params.section_length * (Kind::ALL.len() * params.energy_levels.len()) as Real;
    if !(estimate <= MAX_POLICIES as Real) {
        return Err(Error::TooManyPolicies {
            estimate,
            limit: MAX_POLICIES,
        });
    }
    let (sections, skipped) = sections(model, params);
    let fastest = params
        .forward_speed
        .hi
        .abs()
        .max(params.forward_speed.lo.abs())
        .max(params.stop_speed);
    let energy = params
        .energy_levels
        .iter()
        .skip(1)
        .fold(params.energy_levels[0], |a, b| a.hull(b));
    let envelope = Envelope {
        speed: Interval::new(-fastest, fastest),
        energy,
    };
    let mut policies =
        Vec::with_capacity(sections.len() * Kind::ALL.len() * params.energy_levels.len());
    for section in &sections {
        for kind in Kind::ALL {
            let (speed_in, speed_out, dy) = params.ranges(kind);
            for (level, energy) in params.energy_levels.iter().enumerate() {
                let spec = PolicySpec {
                    id: policies.len(),
                    section: *section,
                    kind,
                    level,
                    speed_in,
                    speed_out,
                    energy: *energy,
                    min_height: params.apex_height.lo,
                    controls: ControlBounds {
                        k: params.k,
                        theta: params.theta,
                        dy,
                    },
                    envelope,
                };
                policies.push(Policy::new(model, spec));
            }
        }
    }
    Ok(Generated {
        sections,
        policies,
        skipped,
    })
}
