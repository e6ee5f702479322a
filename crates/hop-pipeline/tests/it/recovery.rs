//! The SLIP gait's recovery hops: from an apex that no domain holds, a hop whose next apex lies
//! in a domain of the plan over the whole ground band, checked by the simulator.

use hop_dynamics::Apex;
use hop_executive::{Executive, SlipGait};
use hop_sim::{Command, Controller, Disturbances, FnController, Plant, Sensing, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::scenario;

/// From 150 random apexes over the fig7-slip terrain that no domain holds, every recovery hop the
/// gait makes is simulated (no disturbance) over the map as sensed and moved by the ground band
/// either way: each next apex must be one the executive selects a policy at. Without recovery
/// the gait gives no command at those apexes.
#[test]
fn recovery_hops_land_in_a_domain_over_the_whole_ground_band() {
    let (p, _) = scenario("fig7-slip");
    let s = &p.scenario;
    let Plant::Slip(slip) = s.plant else {
        panic!("fig7-slip has a SLIP plant");
    };
    let executive = Executive::new(&p.model, &p.generated.policies, &p.plan);
    let mut gait = SlipGait::new(
        Executive::new(&p.model, &p.generated.policies, &p.plan),
        s.params,
        slip,
    )
    .with_terrain(s.sensed.clone());
    let mut plain = SlipGait::new(
        Executive::new(&p.model, &p.generated.policies, &p.plan),
        s.params,
        slip,
    )
    .with_terrain(s.sensed.clone())
    .with_recovery(false);
    let band = SlipGait::<Executive<'_>>::GROUND_BAND;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut outside, mut recovered) = (0, 0);
    while outside < 150 {
        let y = rng.random_range(0.1..10.5);
        let ground = s.sensed.height_at(y);
        let x = Apex::new(
            y,
            ground + 0.4 + rng.random_range(0.3..1.5),
            rng.random_range(-0.5..2.5),
        );
        if executive.select(&x).is_some() || !s.sensed.is_free(x.y, x.z) {
            continue;
        }
        outside += 1;
        assert_eq!(plain.decide(&x), None, "no recovery: no command at {x:?}");
        let Some(command) = gait.decide(&x) else {
            continue;
        };
        let slip_command = command.slip.expect("a SLIP command");
        assert!(slip_command.recovery, "a recovery hop at {x:?}");
        assert_eq!(command.policy, None);
        recovered += 1;
        for dz in [0.0, -band, band] {
            let terrain = s.sensed.shifted(0.0, dz);
            let mut once = Some(command);
            let mut replay = FnController(move |_: &Apex| -> Option<Command> { once.take() });
            let run = World {
                params: &s.params,
                plant: &s.plant,
                ground: &terrain,
                disturbances: &Disturbances::default(),
                config: &s.sim,
                sensing: &Sensing::default(),
            }
            .run(x, &mut replay as &mut dyn Controller);
            let next = run.apexes.get(1).unwrap_or_else(|| {
                panic!(
                    "the recovery hop from {x:?} (ground {dz:+}) ends: {}",
                    run.outcome
                )
            });
            assert!(
                executive.select(&next.state).is_some(),
                "the recovery hop from {x:?} (ground {dz:+}) lands at {:?}, in no domain",
                next.state
            );
        }
    }
    assert_eq!(gait.recoveries(), recovered);
    // Measured: 47 of the 150 (many of the others are far above or beside every domain); a
    // broken search finds none.
    assert!(recovered >= 40, "{recovered} of {outside} recovered");
    eprintln!("{recovered} of {outside} apexes outside every domain recovered");
}
