//! Apex-to-apex simulator of the simplified hopper on the *actual* terrain.
//!
//! The body flies under gravity and a horizontal wind force, integrated numerically (RK4) with
//! exact event location against the virtual terrain (the ground raised by the leg rest length
//! `l0`), and bounces with the instantaneous stance map of `hop-dynamics` using the control chosen
//! by a [`Controller`] from a noisy measurement of the apex, perturbed by actuation error. Every
//! random draw comes from the run's seed, one independent stream per disturbance.
//!
//! Frames: `y` horizontal (east positive), `z` vertical (up, absolute), time `t` absolute from the
//! start apex at `t = 0`.
//!
//! ```
//! use hop_dynamics::{Apex, Control, Params};
//! use hop_sim::{Disturbances, ReplayController, SimConfig, simulate};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 5.0, 0.0)]).unwrap();
//! let config = SimConfig { max_hops: 3, ..SimConfig::default() };
//! // Bounce in place: k = 1, theta = 0, no stance shift.
//! let mut controller = ReplayController::new(vec![Control::new(1.0, 0.0, 0.0); 3]);
//! let start = Apex::new(1.0, 1.2, 0.0);
//! let run = simulate(&Params::default(), &ground, start, &mut controller, &Disturbances::default(), &config);
//! assert_eq!(run.hops(), 3);
//! ```
//!
//! A SLIP, or a hopper that senses the terrain, runs in a [`World`]:
//!
//! ```
//! use hop_dynamics::{Apex, Params};
//! use hop_sim::{Command, Disturbances, FnController, Plant, Sensing, SimConfig, World};
//! use hop_slip::{SlipControl, SlipParams};
//! use hop_terrain::{PieceSpec, Terrain};
//! let ground = Terrain::new(&[PieceSpec::ground(0.0, 5.0, 0.0)]).unwrap();
//! let world = World {
//!     params: &Params::default(),
//!     plant: &Plant::Slip(SlipParams::default()),
//!     ground: &ground,
//!     disturbances: &Disturbances::default(),
//!     config: &SimConfig { max_hops: 3, ..SimConfig::default() },
//!     sensing: &Sensing { touchdown: true, horizon: None },
//! };
//! // Hop in place with the neutral SLIP control.
//! let neutral = SlipParams::default().neutral();
//! let mut controller = FnController(move |_: &Apex| Some(Command::slip(neutral)));
//! let run = world.run(Apex::new(1.0, 1.2, 0.0), &mut controller);
//! assert_eq!(run.hops(), 3);
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod config;
mod controller;
mod error;
mod flight;
mod plant;
mod random;
mod run;
mod sensing;
mod sim;
mod slip;

pub use config::{
    ActuationError, Disturbances, MAX_GUST_COMPONENTS, MeasurementNoise, SimConfig, Tolerance, Wind,
};
pub use controller::{Command, Controller, FnController, ReplayController, SlipCommand};
pub use error::{Error, Result};
pub use flight::{MAX_FLIGHT_STEPS, PATH_SAMPLE_INTERVAL};
pub use plant::Plant;
pub use random::WindForce;
pub use run::{ApexRecord, CrashCause, Outcome, Run, SlipRecord};
pub use sensing::{Observation, Sensing};
pub use sim::{World, simulate};
