//! Policy-generation parameters (the paper's Section IV-B) and policy kinds.

use hop_dynamics::{Interval, Real};

/// The six policy kinds of a section: incoming direction, then outgoing direction (or stop).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Forward in, forward out.
    Ff,
    /// Backward in, backward out.
    Bb,
    /// Forward in, backward out.
    Fb,
    /// Backward in, forward out.
    Bf,
    /// Slow forward in, stop.
    Fs,
    /// Slow backward in, stop.
    Bs,
}

impl Kind {
    /// All kinds, in naming order.
    pub const ALL: [Kind; 6] = [Kind::Ff, Kind::Bb, Kind::Fb, Kind::Bf, Kind::Fs, Kind::Bs];

    /// Two-letter name: `ff`, `bb`, `fb`, `bf`, `fs`, `bs`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Ff => "ff",
            Kind::Bb => "bb",
            Kind::Fb => "fb",
            Kind::Bf => "bf",
            Kind::Fs => "fs",
            Kind::Bs => "bs",
        }
    }

    /// `true` for the stopping kinds `fs`, `bs`.
    pub fn is_stop(self) -> bool {
        matches!(self, Kind::Fs | Kind::Bs)
    }
}

/// Which sign the stance shift of a step that leaves in a direction may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ShiftSign {
    /// The paper's convention: shifts in the direction of travel only (`exit_shift` forward, its
    /// mirror backward). The last section before a step up then has no forward exit.
    Travel,
    /// Either sign wherever the geometry needs it: a policy whose every travel-signed shift is
    /// blocked (a wall ahead) gets the hull of `exit_shift` and its mirror instead.
    #[default]
    Needed,
    /// Either sign for every leaving policy: `dy` in the hull of `exit_shift` and its mirror.
    Either,
}

impl ShiftSign {
    /// The name used in scenario files: `travel`, `needed`, `either`.
    pub fn name(self) -> &'static str {
        match self {
            ShiftSign::Travel => "travel",
            ShiftSign::Needed => "needed",
            ShiftSign::Either => "either",
        }
    }
}

/// Parameters of policy generation. Every number has the paper's value as default, except the
/// envelope (apex heights `[0.05, 3.5]` above the virtual surface and the energy levels reaching
/// them at every speed up to 2.5 m/s) and the stance-shift sign, which go beyond it.
#[derive(Debug, Clone, PartialEq)]
pub struct GenerationParams {
    /// Largest length `l_g` of a foothold section, m (0.25): a ground piece of length `L` is cut
    /// into `ceil(L / l_g)` equal sections (the paper's future work: variable-length sections).
    pub section_length: Real,
    /// Apex speed range of forward motion `R_V`, m/s (`[0, 2.5]`); backward is its mirror.
    pub forward_speed: Interval,
    /// Top speed `eps` of the slow motion the stopping kinds accept, m/s (0.5).
    pub stop_speed: Real,
    /// Global apex flight-height range above the section's virtual surface, m (`[0.05, 3.5]`; the
    /// paper's `[0.2, 3]`);
    /// its lower end is the minimum apex height `h_min`.
    pub apex_height: Interval,
    /// Energy levels `R_E`, as equivalent heights `H = (z - z_v) + yd^2 / (2 g)` above the
    /// section's virtual surface, m. Neighbouring levels overlap.
    pub energy_levels: Vec<Interval>,
    /// Allowed velocity gain `k` (`[0.5, 2]`).
    pub k: Interval,
    /// Allowed surface angle `theta`, rad (`[-pi/2, pi/2]`).
    pub theta: Interval,
    /// Stance shift of steps that leave forward, m (`[0, 0.5]`); backward uses its mirror.
    pub exit_shift: Interval,
    /// Stance shift of stopping steps, m (`[-0.25, 0.25]`).
    pub stop_shift: Interval,
    /// The sign of the stance shift of leaving steps ([`ShiftSign::Needed`]; the paper's is
    /// [`ShiftSign::Travel`]).
    pub shift_sign: ShiftSign,
}

impl GenerationParams {
    /// The defaults with the paper's envelope: apex heights `[0.2, 3]` above the virtual surface
    /// and four energy levels `[0.2, 0.7]`, `[0.5, 1.3]`, `[1.0, 2.2]`, `[1.8, 3.0]` (those of
    /// `scenarios/long-100m.ron` and `long-1km.ron`): 24 policies per section, 960 on the fig7 and
    /// fig9 maps (the issue 8 performance targets are stated for this case).
    pub fn paper_envelope() -> Self {
        Self {
            apex_height: Interval::new(0.2, 3.0),
            energy_levels: vec![
                Interval::new(0.2, 0.7),
                Interval::new(0.5, 1.3),
                Interval::new(1.0, 2.2),
                Interval::new(1.8, 3.0),
            ],
            ..Self::default()
        }
    }
}

impl Default for GenerationParams {
    fn default() -> Self {
        Self {
            section_length: 0.25,
            forward_speed: Interval::new(0.0, 2.5),
            stop_speed: 0.5,
            apex_height: Interval::new(0.05, 3.5),
            energy_levels: vec![
                Interval::new(0.05, 0.4),
                Interval::new(0.2, 0.7),
                Interval::new(0.5, 1.3),
                Interval::new(1.0, 2.2),
                Interval::new(1.8, 3.0),
                Interval::new(2.6, 3.85),
            ],
            k: Interval::new(0.5, 2.0),
            theta: Interval::new(-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
            exit_shift: Interval::new(0.0, 0.5),
            stop_shift: Interval::new(-0.25, 0.25),
            shift_sign: ShiftSign::Needed,
        }
    }
}
