//! The apex-to-apex simulation loop.

use hop_dynamics::flight::Touchdown;
use hop_dynamics::stance::stance;
use hop_dynamics::{Apex, Control, Interval, Params, Real, Vector2};
use hop_terrain::{ContactKind, Terrain};
use rand_chacha::ChaCha8Rng;

use crate::flight::{FlightEnd, FlightState, Integrator, PathRecorder, Surfaces};
use crate::random::{Stream, WindForce, normal3, stream_rng};
use crate::sensing::{self, Sensing};
use crate::{
    ApexRecord, Controller, CrashCause, Disturbances, Error, Outcome, Plant, Run, SimConfig,
};

/// The measured apex: `X~ = X + (s_y n1, s_z n2, s_yd n3)` with standard normal `n_i`.
fn measure(apex: &Apex, disturbances: &Disturbances, rng: &mut ChaCha8Rng) -> Apex {
    let [n1, n2, n3] = normal3(rng);
    let sigma = disturbances.measurement;
    Apex::new(
        apex.y + sigma.y * n1,
        apex.z + sigma.z * n2,
        apex.yd + sigma.yd * n3,
    )
}

/// The applied control: `(k (1 + s_k n1), theta + s_theta n2, dy + s_dy n3)`.
fn actuate(control: &Control, disturbances: &Disturbances, rng: &mut ChaCha8Rng) -> Control {
    let [n1, n2, n3] = normal3(rng);
    let sigma = disturbances.actuation;
    Control::new(
        control.k * (1.0 + sigma.k * n1),
        control.theta + sigma.theta * n2,
        control.dy + sigma.dy * n3,
    )
}

/// Checks every input of [`simulate`].
fn validate(start: &Apex, disturbances: &Disturbances, config: &SimConfig) -> Result<(), Error> {
    if !start.is_finite() {
        return Err(Error::NonFiniteStart {
            y: start.y,
            z: start.z,
            yd: start.yd,
        });
    }
    disturbances.validate()?;
    config.validate()
}

/// The stretch a scan from the apex `(y, yd)` sees: `horizon` ahead, `[y, y + horizon]` moving
/// forward and `[y - horizon, y]` backward; at rest (`yd = 0`) both ways, `[y - horizon, y +
/// horizon]`, since the drop lands at `y` itself and the ground on either side of it decides.
fn scan_span(y: Real, yd: Real, horizon: Real) -> Interval {
    if yd > 0.0 {
        Interval::new(y, y + horizon)
    } else if yd < 0.0 {
        Interval::new(y - horizon, y)
    } else {
        Interval::new(y - horizon, y + horizon)
    }
}

/// Simulates the hopper on the real terrain `actual_ground` from the apex `start` (at `t = 0`).
///
/// The body bounces off the virtual terrain `actual_ground.raised(l0)`. At every apex `X_n`: the
/// run ends when `|X_n - X_goal|` is within tolerance (reached goal) or `n = max_hops` (out of
/// hops); otherwise the controller sees `X~_n = X_n + noise` and picks `u_n` (none: no policy),
/// the applied control is `u~_n = (k (1 + e_k), theta + e_theta, dy + e_dy)`, the descent
/// `y'' = F(t)/m, z'' = -g` is integrated to the first contact, a touchdown on a ground top at
/// `(y_td, z_v)` with velocity `v` gives the liftoff `y_lo = y_td + dy`,
/// `v' = v - (1 + k)(v . n) n` (the stretch `[y_td, y_lo]` at `z_v` must be free and `vz' > 0`),
/// and the ascent is integrated to the apex at `t_lo + vz' / g`. Every other contact is a crash.
/// Invalid inputs end the run at once as [`Outcome::Invalid`]; nothing panics.
pub fn simulate(
    params: &Params,
    actual_ground: &Terrain,
    start: Apex,
    controller: &mut dyn Controller,
    disturbances: &Disturbances,
    config: &SimConfig,
) -> Run {
    World {
        params,
        plant: &Plant::Ball,
        ground: actual_ground,
        disturbances,
        config,
        sensing: &Sensing::default(),
    }
    .run(start, controller)
}

/// Everything a run happens in but its start and its controller: the hopper, the simulated
/// plant, the real ground, the disturbances, the integrator and hop limits, and what the hopper
/// senses. [`World::run`] simulates it; [`simulate`] is the ball's short form.
#[derive(Debug, Clone, Copy)]
pub struct World<'a> {
    /// The hopper (mass, gravity, leg length).
    pub params: &'a Params,
    /// What is simulated: the ball, or a SLIP.
    pub plant: &'a Plant,
    /// The real terrain (not raised by the leg).
    pub ground: &'a Terrain,
    /// Wind, measurement noise and actuation error, and their seed.
    pub disturbances: &'a Disturbances,
    /// Time step, hop limit, goal.
    pub config: &'a SimConfig,
    /// What the controller observes of the terrain (`Sensing::default()`: nothing).
    pub sensing: &'a Sensing,
}

impl World<'_> {
    /// Simulates the world's plant from the apex `start` (at `t = 0`) under `controller`.
    ///
    /// For [`Plant::Ball`] this is [`simulate`] with sensing. For [`Plant::Slip`] the apex loop
    /// (goal test, measurement, controller, hop limit) is the same and the bounce is the SLIP's
    /// (see the `slip` module): the leg swings to the commanded touchdown angle at the apex, the
    /// foot's descent is integrated to its contact with the real terrain, the stance is
    /// integrated around the foot against the real terrain, and the ascent (the leg held at its
    /// liftoff geometry) to the apex. With sensing, after each touchdown on ground the controller
    /// observes the contact height (a SLIP's after its bounce, at the foot), and at each apex,
    /// before it decides, the forward scan (see [`Sensing`]). Invalid inputs end the run at once
    /// as [`Outcome::Invalid`]; nothing panics.
    pub fn run(&self, start: Apex, controller: &mut dyn Controller) -> Run {
        let World {
            params,
            plant,
            ground: actual_ground,
            disturbances,
            config,
            sensing,
        } = *self;
        let mut run = Run {
            apexes: Vec::new(),
            outcome: Outcome::OutOfHops,
            path: Vec::new(),
        };
        if let Err(e) = validate(&start, disturbances, config)
            .and_then(|()| plant.validate(params).map_err(Error::from))
        {
            run.outcome = Outcome::Invalid(e);
            return run;
        }
        let virtual_terrain = actual_ground.raised(params.leg_length());
        let surfaces = Surfaces::new(&virtual_terrain);
        let wind = WindForce::new(&disturbances.wind, disturbances.seed);
        let mut measurement_rng = stream_rng(disturbances.seed, Stream::Measurement);
        let mut actuation_rng = stream_rng(disturbances.seed, Stream::Actuation);
        let mut sensing_rng = stream_rng(disturbances.seed, Stream::Sensing);
        let height_noise = disturbances.measurement.z;
        let integrator = Integrator {
            mass: params.mass(),
            gravity: params.gravity(),
            wind: &wind,
            time_step: config.time_step,
            surfaces: &surfaces,
        };
        let mut path = PathRecorder::default();

        let mut apex = start;
        let mut apex_time = 0.0;
        path.event(Vector2::new(apex.y, apex.z));
        if !virtual_terrain.is_free(apex.y, apex.z) {
            let measured = measure(&apex, disturbances, &mut measurement_rng);
            run.apexes.push(ApexRecord::new(apex, measured, apex_time));
            run.outcome = Outcome::Crashed {
                point: Vector2::new(apex.y, apex.z),
                cause: CrashCause::StartInside,
            };
            run.path = path.points;
            return run;
        }

        let mut hop = 0;
        run.outcome = loop {
            let measured = measure(&apex, disturbances, &mut measurement_rng);
            let mut record = ApexRecord::new(apex, measured, apex_time);
            if config.tolerance.accepts(&apex, &config.goal) {
                run.apexes.push(record);
                break Outcome::ReachedGoal;
            }
            if hop >= config.max_hops {
                run.apexes.push(record);
                break Outcome::OutOfHops;
            }
            if let Some(horizon) = sensing.horizon {
                let span = scan_span(apex.y, apex.yd, horizon);
                let seen = sensing::scan(actual_ground, span, height_noise, &mut sensing_rng);
                controller.observe(&seen);
            }
            let Some(command) = controller.decide(&measured) else {
                run.apexes.push(record);
                break Outcome::NoPolicy;
            };
            record.command = Some(command);
            if let Plant::Slip(slip) = plant {
                let bounce = crate::slip::Bounce {
                    params,
                    slip,
                    ground: actual_ground,
                    wind: &wind,
                    time_step: config.time_step,
                    disturbances,
                };
                match bounce.run(
                    &apex,
                    apex_time,
                    &command,
                    &mut record,
                    &mut actuation_rng,
                    &mut path,
                    hop,
                ) {
                    Ok((next, time)) => {
                        if let (true, Some(stance)) = (sensing.touchdown, &record.slip) {
                            let felt = sensing::foot_contact(
                                stance.foot.x,
                                stance.foot.y,
                                height_noise,
                                &mut sensing_rng,
                            );
                            controller.observe(&felt);
                        }
                        run.apexes.push(record);
                        apex = next;
                        apex_time = time;
                        hop += 1;
                        continue;
                    }
                    Err(outcome) => {
                        run.apexes.push(record);
                        break outcome;
                    }
                }
            }
            let applied = actuate(&command.control, disturbances, &mut actuation_rng);
            record.applied = Some(applied);
            if !applied.is_finite() {
                run.apexes.push(record);
                break Outcome::Invalid(Error::NonFiniteControl {
                    hop,
                    control: applied,
                });
            }

            // Descent from the apex: vz = 0 there.
            let apex_state = FlightState {
                position: Vector2::new(apex.y, apex.z),
                velocity: Vector2::new(apex.yd, 0.0),
            };
            let (touchdown_time, touchdown_state, contact) =
                match integrator.fly(apex_state, apex_time, None, &mut path) {
                    Ok(FlightEnd::Contact {
                        time,
                        state,
                        contact,
                    }) => (time, state, contact),
                    // A descent without an end time only ends at a contact.
                    Ok(FlightEnd::Reached { .. }) => {
                        run.apexes.push(record);
                        break Outcome::Invalid(Error::FlightTooLong {
                            max_steps: crate::flight::MAX_FLIGHT_STEPS,
                        });
                    }
                    Err(e) => {
                        run.apexes.push(record);
                        break Outcome::Invalid(e);
                    }
                };
            let ContactKind::Ground(_) = contact.kind else {
                run.apexes.push(record);
                break Outcome::Crashed {
                    point: contact.point,
                    cause: CrashCause::from_contact(contact.kind),
                };
            };

            // Stance: instantaneous, at the virtual surface height z_v.
            let touchdown = Touchdown {
                y: contact.point.x,
                z: contact.point.y,
                velocity: touchdown_state.velocity,
            };
            if sensing.touchdown {
                let felt = sensing::touchdown(
                    touchdown.y,
                    touchdown.z,
                    params.leg_length(),
                    height_noise,
                    &mut sensing_rng,
                );
                controller.observe(&felt);
            }
            record.touchdown = Some(contact.point);
            record.touchdown_time = Some(touchdown_time);
            record.touchdown_velocity = Some(touchdown.velocity);
            let liftoff = stance(&touchdown, &applied);
            if !(liftoff.y.is_finite() && liftoff.velocity.is_finite()) {
                run.apexes.push(record);
                break Outcome::Invalid(Error::NonFiniteLiftoff { hop });
            }
            if !virtual_terrain.stretch_is_free(touchdown.y, liftoff.y, touchdown.z) {
                let point = surfaces
                    .stretch_block(touchdown.y, liftoff.y, touchdown.z)
                    .unwrap_or(contact.point);
                path.event(point);
                run.apexes.push(record);
                break Outcome::Crashed {
                    point,
                    cause: CrashCause::StanceShift,
                };
            }
            let liftoff_point = Vector2::new(liftoff.y, liftoff.z);
            record.liftoff = Some(liftoff_point);
            record.liftoff_velocity = Some(liftoff.velocity);
            path.event(liftoff_point);
            if liftoff.velocity.y.is_nan() || liftoff.velocity.y <= 0.0 {
                run.apexes.push(record);
                break Outcome::Crashed {
                    point: liftoff_point,
                    cause: CrashCause::NoLiftoff,
                };
            }

            // Ascent to the apex: vz is linear in t, so the apex is at t_lo + vz' / g.
            let liftoff_state = FlightState {
                position: liftoff_point,
                velocity: liftoff.velocity,
            };
            let ascent_duration = liftoff.velocity.y / params.gravity();
            let flight = integrator.fly(
                liftoff_state,
                touchdown_time,
                Some(ascent_duration),
                &mut path,
            );
            run.apexes.push(record);
            match flight {
                Ok(FlightEnd::Reached { time, state }) => {
                    apex = Apex::new(state.position.x, state.position.y, state.velocity.x);
                    apex_time = time;
                    path.event(state.position);
                }
                Ok(FlightEnd::Contact { contact, .. }) => {
                    break Outcome::Crashed {
                        point: contact.point,
                        cause: CrashCause::from_contact(contact.kind),
                    };
                }
                Err(e) => break Outcome::Invalid(e),
            }
            hop += 1;
        };
        run.path = path.points;
        run
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hop_terrain::{PieceSpec, Surface};

    #[test]
    fn stretch_block_finds_the_face() {
        let ground = Terrain::new(&[
            PieceSpec {
                start: 0.0,
                end: 1.0,
                height: 0.0,
                surface: Surface::Ground,
            },
            PieceSpec {
                start: 1.0,
                end: 2.0,
                height: 0.5,
                surface: Surface::Ground,
            },
        ])
        .unwrap();
        let surfaces = Surfaces::new(&ground);
        assert_eq!(surfaces.stretch_block(0.5, 0.9, 0.0), None);
        assert_eq!(
            surfaces.stretch_block(0.5, 1.2, 0.0),
            Some(Vector2::new(1.0, 0.0))
        );
        assert_eq!(surfaces.stretch_block(1.5, 0.2, 0.5), None);
        assert_eq!(surfaces.stretch_block(0.5, -0.2, 0.0), None);
        assert_eq!(surfaces.stretch_block(1.5, 2.5, 0.5), None);
    }
}
