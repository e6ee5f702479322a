//! The plant the simulator moves: the planner's own ball or a SLIP.

use hop_dynamics::Params;
use hop_slip::SlipParams;

/// What bounces: the "controllable ball" of the planner (instantaneous stance map on the virtual
/// terrain) or a spring-loaded inverted pendulum (integrated stance around a foot on the real
/// terrain).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Plant {
    /// The controllable ball (the default).
    #[default]
    Ball,
    /// A SLIP with these parameters.
    Slip(SlipParams),
}

impl Plant {
    /// Checks the plant's parameters for the hopper `params`.
    pub fn validate(&self, params: &Params) -> Result<(), hop_slip::Error> {
        match self {
            Plant::Ball => Ok(()),
            Plant::Slip(s) => s.validate(params),
        }
    }

    /// `true` for a SLIP.
    pub fn is_slip(&self) -> bool {
        matches!(self, Plant::Slip(_))
    }

    /// Short name: `ball` or `slip`.
    pub fn name(&self) -> &'static str {
        match self {
            Plant::Ball => "ball",
            Plant::Slip(_) => "slip",
        }
    }
}
