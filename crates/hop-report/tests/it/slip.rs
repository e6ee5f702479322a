//! A SLIP run in the report: trace fields, hop table rows, legs in the figure.

use hop_dynamics::{Apex, Params};
use hop_report::{TraceInput, slip_hop_rows, slip_legs, trace};
use hop_sim::{Command, Disturbances, FnController, Plant, Sensing, SimConfig, World};
use hop_slip::{SlipControl, SlipParams};
use hop_terrain::{PieceSpec, Terrain};

fn slip_run() -> hop_sim::Run {
    let terrain = Terrain::new(&[PieceSpec::ground(-5.0, 20.0, 0.0)]).unwrap();
    let mut n = 0;
    let mut c = FnController(move |_: &Apex| {
        n += 1;
        (n <= 2).then(|| Command::slip(SlipControl::new(0.1, 4000.0, 4500.0)))
    });
    World {
        params: &Params::default(),
        plant: &Plant::Slip(SlipParams::default()),
        ground: &terrain,
        disturbances: &Disturbances::default(),
        config: &SimConfig {
            goal: Apex::new(1e6, 1e6, 0.0),
            max_hops: 5,
            ..SimConfig::default()
        },
        sensing: &Sensing::default(),
    }
    .run(Apex::new(0.0, 1.0, 1.0), &mut c)
}

#[test]
fn slip_runs_carry_their_stances_into_trace_table_and_figure() {
    let run = slip_run();
    assert_eq!(run.hops(), 2, "{}", run.outcome);
    let t = trace(&TraceInput {
        scenario: "slip",
        policies: &[],
        instances: &[],
        runs: &[("open_loop", &run)],
    });
    assert_eq!(t.plant, "slip");
    let apexes = &t.runs[0].apexes;
    let first = apexes[0].slip.as_ref().expect("a SLIP stance");
    assert_eq!(first.control[0], Some(0.1));
    assert_eq!(first.foot[1], Some(0.0));
    assert!(first.stance_duration.unwrap() > 0.0);
    // A replayed control has no deadbeat solve.
    assert_eq!(first.residual, None);
    assert!(apexes.last().unwrap().slip.is_none());
    let rows = slip_hop_rows(&run, &[]);
    assert_eq!(rows.len(), 2);
    let ahead = rows[0].foot_ahead.unwrap();
    assert!(
        (ahead - 0.4 * 0.1f64.sin()).abs() < 1e-12,
        "foot ahead {ahead}"
    );
    assert_eq!(slip_legs(&run).len(), 4);
}
