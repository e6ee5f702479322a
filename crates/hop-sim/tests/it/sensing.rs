//! Sensing: touchdown heights and forward scans report the actual terrain; without sensing a run
//! is unchanged; noise is seeded and leaves the other streams alone.

use crate::common::*;
use hop_dynamics::{Apex, Control};
use hop_sim::{
    Command, Controller, Disturbances, MeasurementNoise, Observation, Sensing, World, simulate,
};
use hop_terrain::Surface;

/// Replays a control sequence and records what it observes.
struct Recorder {
    controls: Vec<Control>,
    next: usize,
    seen: Vec<(usize, Observation)>,
}

impl Controller for Recorder {
    fn decide(&mut self, _measured: &Apex) -> Option<Command> {
        let c = *self.controls.get(self.next)?;
        self.next += 1;
        Some(Command::new(c))
    }
    fn observe(&mut self, observation: &Observation) {
        self.seen.push((self.next, observation.clone()));
    }
}

fn world() -> hop_terrain::Terrain {
    terrain(&[
        ground(0.0, 1.0, -0.2),
        ground(1.0, 2.0, 0.0),
        hole(2.0, 2.5, -1.0),
        ground(2.5, 6.0, 0.1),
    ])
}

/// A run of `plant` over `actual` with `sensing`, `hops` hops at most, from `start`.
fn sensed_run(
    plant: &hop_sim::Plant,
    actual: &hop_terrain::Terrain,
    disturbances: &Disturbances,
    hops: usize,
    sensing: &Sensing,
    start: Apex,
    c: &mut dyn Controller,
) -> hop_sim::Run {
    World {
        params: &params(),
        plant,
        ground: actual,
        disturbances,
        config: &config(hops, 1e-3),
        sensing,
    }
    .run(start, c)
}

fn recorder() -> Recorder {
    Recorder {
        controls: vec![Control::SYMMETRIC; 6],
        next: 0,
        seen: Vec::new(),
    }
}

#[test]
fn touchdowns_and_scans_report_the_actual_terrain() {
    let actual = world();
    let sensing = Sensing {
        touchdown: true,
        horizon: Some(2.0),
    };
    let mut c = recorder();
    let run = sensed_run(
        &hop_sim::Plant::Ball,
        &actual,
        &Disturbances::default(),
        6,
        &sensing,
        Apex::new(0.2, 1.0, 0.5),
        &mut c,
    );
    let touchdowns: Vec<_> = run.apexes.iter().filter_map(|a| a.touchdown).collect();
    assert!(touchdowns.len() >= 3, "{:?}", run.outcome);
    let felt: Vec<_> = c
        .seen
        .iter()
        .filter_map(|(_, o)| match o {
            Observation::Touchdown { y, height } => Some((*y, *height)),
            Observation::Scan { .. } => None,
        })
        .collect();
    assert_eq!(felt.len(), touchdowns.len());
    for ((y, h), p) in felt.iter().zip(&touchdowns) {
        assert_eq!(*y, p.x);
        assert!((h - actual.height_at(*y)).abs() < 1e-9, "{y}: {h}");
    }
    let mut scans = 0;
    for (hop, o) in &c.seen {
        let Observation::Scan { span, pieces } = o else {
            continue;
        };
        scans += 1;
        let apex = run.apexes[*hop].state;
        assert_eq!(span.lo, apex.y);
        assert_eq!(span.hi, apex.y + 2.0);
        assert_eq!(pieces.first().unwrap().start, span.lo);
        assert_eq!(pieces.last().unwrap().end, span.hi);
        for w in pieces.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        for p in pieces {
            let mid = 0.5 * (p.start + p.end);
            assert_eq!(p.height, actual.height_at(mid));
            let piece = actual
                .piece_index_at(mid)
                .map(|i| actual.pieces()[i].surface);
            assert_eq!(piece.unwrap_or(Surface::Hole), p.surface);
        }
    }
    let decided = run.apexes.iter().filter(|a| a.command.is_some()).count();
    assert_eq!(scans, decided);
}

/// The scan looks the way the hopper moves; at rest (`yd = 0`, where the drop lands at `y`
/// itself) both ways. Scanning only ahead left the corrected map with a step right under a
/// hopper at rest, and no domain held its start (fig9-off variants started at `y >= 0.3`).
#[test]
fn a_scan_looks_ahead_and_at_rest_both_ways() {
    let actual = world();
    let sensing = Sensing {
        touchdown: false,
        horizon: Some(1.5),
    };
    for (start, expected) in [
        (Apex::new(4.0, 1.0, 0.5), [0.0, 1.5]),
        (Apex::new(4.0, 1.0, -0.5), [-1.5, 0.0]),
        (Apex::new(4.0, 1.0, 0.0), [-1.5, 1.5]),
    ] as [(Apex, [f64; 2]); 3]
    {
        let mut c = recorder();
        let run = sensed_run(
            &hop_sim::Plant::Ball,
            &actual,
            &Disturbances::default(),
            3,
            &sensing,
            start,
            &mut c,
        );
        let spans: Vec<_> = c
            .seen
            .iter()
            .filter_map(|(hop, o)| match o {
                Observation::Scan { span, .. } => Some((*hop, *span)),
                Observation::Touchdown { .. } => None,
            })
            .collect();
        assert_eq!(spans.len(), 3, "{:?}", run.outcome);
        for (hop, span) in spans {
            let y = run.apexes[hop].state.y;
            assert_eq!(
                [span.lo, span.hi],
                expected.map(|d| y + d),
                "start {start:?}"
            );
        }
    }
}

#[test]
fn sensing_changes_nothing_of_the_run() {
    assert_eq!(Sensing::NOTHING, Sensing::default());
    assert!(Sensing::NOTHING.is_off());
    let actual = world();
    let disturbances = Disturbances {
        seed: 3,
        measurement: MeasurementNoise {
            y: 0.01,
            z: 0.01,
            yd: 0.01,
        },
        ..Disturbances::default()
    };
    let start = Apex::new(0.2, 1.0, 0.5);
    let plain = simulate(
        &params(),
        &actual,
        start,
        &mut recorder(),
        &disturbances,
        &config(6, 1e-3),
    );
    let mut c = recorder();
    let sensed = sensed_run(
        &hop_sim::Plant::Ball,
        &actual,
        &disturbances,
        6,
        &Sensing {
            touchdown: true,
            horizon: Some(1.5),
        },
        start,
        &mut c,
    );
    assert_eq!(plain, sensed);
    // The sensed heights are noisy (s_z = 0.01) yet near the truth.
    let errors: Vec<f64> = c
        .seen
        .iter()
        .filter_map(|(_, o)| match o {
            Observation::Touchdown { y, height } => Some(height - actual.height_at(*y)),
            Observation::Scan { .. } => None,
        })
        .collect();
    assert!(errors.iter().any(|e| *e != 0.0));
    assert!(errors.iter().all(|e| e.abs() < 0.05), "{errors:?}");
}

/// A SLIP feels the ground where its foot stands: one touchdown observation per completed
/// stance, at the foot's position and the actual height there, before the next decision.
#[test]
fn a_slip_feels_the_ground_under_its_foot() {
    let actual = world();
    let slip = hop_slip::SlipParams::default();
    let sensing = Sensing {
        touchdown: true,
        horizon: None,
    };
    struct SlipRecorder {
        hops: usize,
        seen: Vec<(usize, Observation)>,
    }
    impl Controller for SlipRecorder {
        fn decide(&mut self, _measured: &Apex) -> Option<Command> {
            if self.hops == 5 {
                return None;
            }
            self.hops += 1;
            Some(Command::slip(hop_slip::SlipControl::new(
                0.03, 4000.0, 4000.0,
            )))
        }
        fn observe(&mut self, observation: &Observation) {
            self.seen.push((self.hops, observation.clone()));
        }
    }
    let mut c = SlipRecorder {
        hops: 0,
        seen: Vec::new(),
    };
    let run = sensed_run(
        &hop_sim::Plant::Slip(slip),
        &actual,
        &Disturbances::default(),
        6,
        &sensing,
        Apex::new(0.2, 1.0, 0.5),
        &mut c,
    );
    let feet: Vec<_> = run
        .apexes
        .iter()
        .filter(|a| a.liftoff.is_some())
        .filter_map(|a| a.slip.as_ref().map(|s| s.foot))
        .collect();
    assert!(feet.len() >= 3, "{:?}", run.outcome);
    assert_eq!(c.seen.len(), feet.len());
    for (k, ((after, o), foot)) in c.seen.iter().zip(&feet).enumerate() {
        // Observed after hop k's decision, before hop k + 1's.
        assert_eq!(*after, k + 1);
        let Observation::Touchdown { y, height } = o else {
            panic!("a touchdown, not {o:?}");
        };
        assert_eq!(*y, foot.x);
        assert_eq!(*height, foot.y);
        assert!(
            (height - actual.height_at(*y)).abs() < 1e-9,
            "{y}: {height}"
        );
    }
}
