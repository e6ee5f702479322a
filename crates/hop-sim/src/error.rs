//! The simulator's error type: inputs a run cannot start (or go on) with.

use hop_dynamics::{Control, Real};

/// What makes a simulation impossible to start or to continue (never a physical crash).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The integration step is not a finite positive number.
    #[error("simulation time step must be finite and positive, got {0}")]
    InvalidTimeStep(Real),
    /// A goal tolerance is NaN or negative.
    #[error("goal tolerance `{field}` must be a non-negative number, got {value}")]
    InvalidTolerance {
        /// `y`, `z` or `yd`.
        field: &'static str,
        /// The offending value.
        value: Real,
    },
    /// The start apex has a NaN or infinite coordinate.
    #[error("start apex must be finite, got (y {y}, z {z}, yd {yd})")]
    NonFiniteStart {
        /// Horizontal position, m.
        y: Real,
        /// Height, m.
        z: Real,
        /// Horizontal speed, m/s.
        yd: Real,
    },
    /// A disturbance magnitude (force, standard deviation) is not finite or is negative.
    #[error("disturbance `{field}` must be finite and non-negative, got {value}")]
    InvalidDisturbance {
        /// Which one, e.g. `measurement.y`.
        field: &'static str,
        /// The offending value.
        value: Real,
    },
    /// The gust period range is not finite, positive and ordered.
    #[error("gust period range must be finite, positive and ordered, got [{lo}, {hi}] s")]
    InvalidGustPeriod {
        /// Shortest period, s.
        lo: Real,
        /// Longest period, s.
        hi: Real,
    },
    /// A gust amplitude with no sinusoid to carry it (it would be silently ignored).
    #[error("gust amplitude {amplitude} N needs at least one gust component, got 0")]
    GustWithoutComponents {
        /// The gust amplitude, N.
        amplitude: Real,
    },
    /// More gust sinusoids than the simulator accepts.
    #[error("too many gust components: {count} (at most {max})")]
    TooManyGustComponents {
        /// Requested number.
        count: usize,
        /// Largest accepted number.
        max: usize,
    },
    /// The control applied at a hop (after actuation error) is not finite.
    #[error("hop {hop}: the applied control (k {k}, theta {theta}, dy {dy}) is not finite", k = control.k, theta = control.theta, dy = control.dy)]
    NonFiniteControl {
        /// Index of the hop (0 for the first bounce).
        hop: usize,
        /// The applied control.
        control: Control,
    },
    /// The stance map produced a non-finite liftoff state (an absurdly large gain).
    #[error("hop {hop}: the liftoff state is not finite")]
    NonFiniteLiftoff {
        /// Index of the hop.
        hop: usize,
    },
    /// A SLIP plant got a command without a SLIP control.
    #[error("hop {hop}: the SLIP plant needs a SLIP control and the controller gave none")]
    MissingSlipControl {
        /// Index of the hop.
        hop: usize,
    },
    /// The SLIP parameters are invalid.
    #[error("SLIP plant: {0}")]
    Slip(#[from] hop_slip::Error),
    /// A flight phase would need more integration steps than the simulator allows.
    #[error("a flight phase needs more than {max_steps} integration steps")]
    FlightTooLong {
        /// The step budget of one flight phase.
        max_steps: usize,
    },
}

/// The simulator's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
