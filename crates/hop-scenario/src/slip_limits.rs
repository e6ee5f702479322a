//! The policy limits `U` a SLIP can follow (`policy_limits: Derived`): shared by the check's dry
//! run and the pipeline, so that `check` plans with the limits `run` uses.

use hop_dynamics::Interval;
use hop_regions::GenerationParams;
use hop_slip::DerivedLimits;

/// The generation parameters with the control limits `U` cut to what the SLIP reaches
/// (`hop_slip::reach`): the table samples six apex heights over `apex_height` and five forward
/// speeds from `stop_speed` to the top of `forward_speed`, and the slow speeds `0`, `stop/2`,
/// `stop` for the stopping shift. The stance-shift ranges are then widened to two section lengths
/// (see the comment inside): the returned [`DerivedLimits`] are the SLIP's own, the returned
/// parameters what the policies use.
pub fn slip_generation(
    params: &hop_dynamics::Params,
    slip: &hop_slip::SlipParams,
    g: &GenerationParams,
) -> (GenerationParams, DerivedLimits) {
    let heights: Vec<_> = (0..6).map(|i| g.apex_height.lerp(i as f64 / 5.0)).collect();
    let fast = Interval::new(
        g.stop_speed.max(g.forward_speed.lo),
        g.forward_speed.hi.max(g.stop_speed),
    );
    let speeds: Vec<_> = (0..5).map(|i| fast.lerp(i as f64 / 4.0)).collect();
    let slow = [0.0, 0.5 * g.stop_speed, g.stop_speed];
    let moving = hop_slip::reach_table(params, slip, &heights, &speeds);
    let slow = hop_slip::reach_table(params, slip, &heights, &slow);
    let limits = hop_slip::derived_limits(&moving, &slow, g.k, g.theta, g.exit_shift, g.stop_shift);
    // A goal of G_f must be reached from *every* touchdown of a section, so the stance-shift
    // range must be longer than a section or G_f is empty (one section long: a single liftoff
    // point). The SLIP's is a few cm: widen it to two sections, as the ball's defaults are.
    let l = g.section_length;
    let exit = limits.exit_shift;
    let exit_shift = Interval::new(exit.lo, exit.hi.max(exit.lo + 2.0 * l));
    let half = limits.stop_shift.hi.max(l);
    let generation = GenerationParams {
        k: limits.k,
        theta: limits.theta,
        exit_shift,
        stop_shift: Interval::new(-half, half),
        ..g.clone()
    };
    (generation, limits)
}
