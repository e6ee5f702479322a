//! Repair against rebuild on the map changes of a mapping run, for `cargo xtask bench --repair`
//! and the `repair_bench` example.
//!
//! The mapping executive runs on the actual terrain (the scenario's hopper and disturbances) and
//! every apex at which the map changed is recorded as the network before the change and the map
//! after it. Each change is then repaired ([`hop_mapping::repair`]) and built from scratch
//! ([`Network::build`]) alternately, round after round, so that both see the same machine load;
//! the two graphs are compared edge for edge.

use std::time::{Duration, Instant};

use hop_dynamics::Apex;
use hop_mapping::{MappingExecutive, Network, RepairStats, repair};
use hop_sim::{Command, Controller, Observation, Run};
use hop_terrain::Terrain;

use crate::{Error, Prepared, Result};

/// One map change of a mapping run: the network before it and the map after it.
#[derive(Debug, Clone)]
pub struct MapChange {
    /// The policies and graph over the map before the change.
    pub before: Network,
    /// The map after the change.
    pub map: Terrain,
}

/// The mapping executive, recording the network before every apex that changes the map.
struct Recording {
    executive: MappingExecutive,
    changes: Vec<MapChange>,
}

impl Controller for Recording {
    fn decide(&mut self, measured: &Apex) -> Option<Command> {
        let before = self.executive.network().clone();
        let command = self.executive.decide(measured);
        if self
            .executive
            .log()
            .last()
            .is_some_and(|h| h.map_changes > 0)
        {
            self.changes.push(MapChange {
                before,
                map: self.executive.map().terrain().clone(),
            });
        }
        command
    }

    fn observe(&mut self, observation: &Observation) {
        self.executive.observe(observation);
    }
}

impl Prepared {
    /// The mapping executive's run on the actual terrain under the scenario's disturbances (the
    /// plant driven by the executive's commands directly, no SLIP gait) and its map changes;
    /// `None` when the scenario's map options are invalid (validation rules them out).
    pub fn map_changes(&self) -> Option<(Run, Vec<MapChange>)> {
        let s = &self.scenario;
        let mut recording = Recording {
            executive: self.mapping_executive()?,
            changes: Vec::new(),
        };
        let run = self
            .world(&s.actual, &s.disturbances, &s.sensing.sensor)
            .run(s.start, &mut recording);
        Some((run, recording.changes))
    }
}

/// The times of one change's repair and rebuild, one per round, and what the repair did.
#[derive(Debug, Clone, PartialEq)]
pub struct RepairTiming {
    /// Wall-clock time of each round's repair.
    pub repair: Vec<Duration>,
    /// Wall-clock time of each round's construction from scratch.
    pub rebuild: Vec<Duration>,
    /// What the (last) repair did.
    pub stats: RepairStats,
    /// Whether every round's repaired graph equals the rebuilt one, edge for edge.
    pub equal: bool,
}

impl RepairTiming {
    /// The median repair time.
    pub fn repair_median(&self) -> Duration {
        median(&self.repair)
    }

    /// The median rebuild time.
    pub fn rebuild_median(&self) -> Duration {
        median(&self.rebuild)
    }
}

/// The median of `times` (the upper one of an even count; zero when empty).
pub fn median(times: &[Duration]) -> Duration {
    let mut sorted = times.to_vec();
    sorted.sort();
    sorted.get(sorted.len() / 2).copied().unwrap_or_default()
}

/// Repairs `change` and builds its map from scratch, alternately, `rounds` times each (at least
/// once), with `prepared`'s generation parameters and graph options.
pub fn time_repair(prepared: &Prepared, change: &MapChange, rounds: usize) -> Result<RepairTiming> {
    let generation = &prepared.scenario.generation;
    let options = &prepared.graph_options;
    let mut timing = RepairTiming {
        repair: Vec::new(),
        rebuild: Vec::new(),
        stats: RepairStats::default(),
        equal: true,
    };
    for _ in 0..rounds.max(1) {
        let t = Instant::now();
        let (repaired, stats) =
            repair(&change.before, &change.map, generation, options).map_err(Error::Mapping)?;
        timing.repair.push(t.elapsed());
        timing.stats = stats;
        let t = Instant::now();
        let model = hop_regions::Model::new(*change.before.model.params(), &change.map);
        let rebuilt = Network::build(model, generation, options).map_err(Error::Mapping)?;
        timing.rebuild.push(t.elapsed());
        timing.equal &= repaired.graph.edges() == rebuilt.graph.edges();
    }
    Ok(timing)
}
