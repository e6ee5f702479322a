//! One SLIP bounce on the real terrain: leg swing at the apex, foot descent, integrated stance,
//! ascent to the next apex.
//!
//! - At the apex the massless leg swings to the applied touchdown angle `phi`; the foot
//!   `(y + l0 sin phi, z - l0 cos phi)` must be in free space (else [`CrashCause::LegInTerrain`]).
//! - Descent: the body's flight (gravity and wind, RK4) is integrated against the real terrain
//!   moved by minus the foot offset, so that the *foot* meets the real terrain where the body
//!   meets the moved one (`Terrain::shifted`); the contact is located as for the ball. A contact
//!   on a ground top is a touchdown with the foot there; a hole's floor, a wall face or the
//!   ground off the map are crashes at the foot.
//! - Stance: `hop_slip::stance::integrate` around the foot (no wind during stance), the leg
//!   segment from foot to body checked against the real terrain (`Terrain::segment_is_free`).
//!   Its failures are the crash causes [`CrashCause::LegBottomedOut`], [`CrashCause::FellOver`],
//!   [`CrashCause::StanceBlocked`], [`CrashCause::NoCompression`], [`CrashCause::NoLiftoff`] and
//!   [`CrashCause::StanceStalled`].
//! - Ascent: the leg keeps its liftoff geometry, and its foot must clear the real terrain (the
//!   moved terrain again, one nanometre below the liftoff foot so that the start is free); the
//!   ascent ends at `t_lo + vz / g`.
//!
//! Actuation error on the SLIP control: `K_d (1 + s_k n1)`, `phi + s_theta n2`,
//! `K_c (1 + s_k n3)` (three normals per hop from the actuation stream, as for the ball; the
//! ball's `s_dy` has no SLIP counterpart).

use hop_dynamics::{Apex, Params, Real, Vector2};
use hop_slip::{SlipControl, SlipParams, StanceFailure};
use hop_terrain::{ContactKind, Terrain};
use rand_chacha::ChaCha8Rng;

use crate::flight::{FlightEnd, FlightState, Integrator, PathRecorder, Surfaces};
use crate::random::{WindForce, normal3};
use crate::{ApexRecord, Command, CrashCause, Disturbances, Error, Outcome, SlipRecord};

/// Clearance of the foot over the ground at the start of the ascent, m.
const ASCENT_CLEARANCE: Real = 1e-9;

/// Everything one SLIP bounce needs.
pub(crate) struct Bounce<'a> {
    pub params: &'a Params,
    pub slip: &'a SlipParams,
    pub ground: &'a Terrain,
    pub wind: &'a WindForce,
    pub time_step: Real,
    pub disturbances: &'a Disturbances,
}

fn crash(point: Vector2, cause: CrashCause) -> Outcome {
    Outcome::Crashed { point, cause }
}

fn stance_cause(failure: StanceFailure) -> CrashCause {
    match failure {
        StanceFailure::BottomedOut => CrashCause::LegBottomedOut,
        StanceFailure::FellOver => CrashCause::FellOver,
        StanceFailure::Blocked => CrashCause::StanceBlocked,
        StanceFailure::NoCompression => CrashCause::NoCompression,
        StanceFailure::NoLiftoff => CrashCause::NoLiftoff,
        StanceFailure::Stalled => CrashCause::StanceStalled,
    }
}

impl Bounce<'_> {
    fn integrator<'s>(&'s self, surfaces: &'s Surfaces) -> Integrator<'s> {
        Integrator {
            mass: self.params.mass(),
            gravity: self.params.gravity(),
            wind: self.wind,
            time_step: self.time_step,
            surfaces,
        }
    }

    fn actuate(&self, u: &SlipControl, rng: &mut ChaCha8Rng) -> SlipControl {
        let [n1, n2, n3] = normal3(rng);
        let sigma = self.disturbances.actuation;
        SlipControl::new(
            u.touchdown_angle + sigma.theta * n2,
            u.compression * (1.0 + sigma.k * n3),
            u.decompression * (1.0 + sigma.k * n1),
        )
    }

    /// The bounce from `apex` at `apex_time`: the next apex and its time, or how the run ends.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        apex: &Apex,
        apex_time: Real,
        command: &Command,
        record: &mut ApexRecord,
        actuation_rng: &mut ChaCha8Rng,
        path: &mut PathRecorder,
        hop: usize,
    ) -> Result<(Apex, Real), Outcome> {
        let Some(slip_command) = command.slip else {
            return Err(Outcome::Invalid(Error::MissingSlipControl { hop }));
        };
        let u = self.actuate(&slip_command.control, actuation_rng);
        record.applied = Some(command.control);
        if !(u.is_finite() && u.compression > 0.0 && u.decompression > 0.0) {
            return Err(Outcome::Invalid(Error::NonFiniteControl {
                hop,
                control: command.control,
            }));
        }
        let l0 = self.params.leg_length();
        let mut slip_record = SlipRecord {
            control: u,
            foot: Vector2::ZERO,
            stance_duration: 0.0,
            min_leg: l0,
            liftoff_angle: u.touchdown_angle,
            liftoff_leg: l0,
            planned_ground: command.surface.map(|z_v| z_v - l0),
            arc: Vec::new(),
        };

        // The leg swings to phi at the apex.
        let (s, c) = u.touchdown_angle.sin_cos();
        let foot_offset = Vector2::new(l0 * s, -l0 * c);
        let body = Vector2::new(apex.y, apex.z);
        let foot_at_apex = body + foot_offset;
        if !self.ground.is_free(foot_at_apex.x, foot_at_apex.y)
            || !self.ground.segment_is_free(foot_at_apex, body)
        {
            record.slip = Some(slip_record);
            return Err(crash(foot_at_apex, CrashCause::LegInTerrain));
        }

        // Descent of the foot onto the real terrain.
        let moved = self.ground.shifted(-foot_offset.x, -foot_offset.y);
        let surfaces = Surfaces::new(&moved);
        let start = FlightState {
            position: body,
            velocity: Vector2::new(apex.yd, 0.0),
        };
        let (touchdown_time, touchdown_state, contact) =
            match self.integrator(&surfaces).fly(start, apex_time, None, path) {
                Ok(FlightEnd::Contact {
                    time,
                    state,
                    contact,
                }) => (time, state, contact),
                Ok(FlightEnd::Reached { .. }) => {
                    record.slip = Some(slip_record);
                    return Err(Outcome::Invalid(Error::FlightTooLong {
                        max_steps: crate::flight::MAX_FLIGHT_STEPS,
                    }));
                }
                Err(e) => {
                    record.slip = Some(slip_record);
                    return Err(Outcome::Invalid(e));
                }
            };
        let foot_point = contact.point + foot_offset;
        let ContactKind::Ground(piece) = contact.kind else {
            record.slip = Some(slip_record);
            return Err(crash(foot_point, CrashCause::from_contact(contact.kind)));
        };
        let foot = Vector2::new(foot_point.x, self.ground.pieces()[piece].height);
        slip_record.foot = foot;
        let touchdown_body = foot - foot_offset;
        record.touchdown = Some(touchdown_body);
        record.touchdown_time = Some(touchdown_time);
        record.touchdown_velocity = Some(touchdown_state.velocity);

        // Stance around the foot, the leg checked against the real terrain.
        let ground = self.ground;
        let free = move |f: Vector2, b: Vector2| ground.segment_is_free(f, b);
        let stance = hop_slip::stance::integrate(
            self.params,
            self.slip,
            &u,
            foot,
            touchdown_state.velocity,
            &free,
            true,
        );
        slip_record.stance_duration = stance.duration;
        slip_record.min_leg = stance
            .max_compression
            .map_or(stance.end.r, |m| m.r)
            .min(stance.end.r);
        slip_record.liftoff_angle = stance.end.theta;
        slip_record.liftoff_leg = stance.end.r;
        for p in &stance.arc {
            path.event(*p);
        }
        slip_record.arc = stance.arc.clone();
        let liftoff_body = stance.end_body();
        let liftoff_time = touchdown_time + stance.duration;
        if let Some(failure) = stance.failure {
            record.slip = Some(slip_record);
            return Err(crash(liftoff_body, stance_cause(failure)));
        }
        let liftoff_velocity = stance.end_velocity();
        record.liftoff = Some(liftoff_body);
        record.liftoff_velocity = Some(liftoff_velocity);
        record.slip = Some(slip_record);
        if !(liftoff_body.is_finite() && liftoff_velocity.is_finite()) {
            return Err(Outcome::Invalid(Error::NonFiniteLiftoff { hop }));
        }

        // Ascent with the leg at its liftoff geometry.
        let liftoff_foot_offset = foot - liftoff_body;
        let moved = self.ground.shifted(
            -liftoff_foot_offset.x,
            -liftoff_foot_offset.y - ASCENT_CLEARANCE,
        );
        let surfaces = Surfaces::new(&moved);
        let ascent = liftoff_velocity.y / self.params.gravity();
        let state = FlightState {
            position: liftoff_body,
            velocity: liftoff_velocity,
        };
        match self
            .integrator(&surfaces)
            .fly(state, liftoff_time, Some(ascent), path)
        {
            Ok(FlightEnd::Reached { time, state }) => {
                path.event(state.position);
                Ok((
                    Apex::new(state.position.x, state.position.y, state.velocity.x),
                    time,
                ))
            }
            Ok(FlightEnd::Contact { contact, .. }) => Err(crash(
                contact.point + liftoff_foot_offset,
                CrashCause::from_contact(contact.kind),
            )),
            Err(e) => Err(Outcome::Invalid(e)),
        }
    }
}
