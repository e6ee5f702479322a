//! One SLIP deadbeat solve (a reachable goal, the ball's start through the correspondences), and
//! one apex-map evaluation (touchdown, integrated stance, apex) for scale.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hop_dynamics::{Apex, Params};
use hop_slip::{DeadbeatOptions, SlipControl, SlipParams, apex_map, from_ball, solve};

fn deadbeat(c: &mut Criterion) {
    let params = Params::default();
    let slip = SlipParams::default();
    let apex = Apex::new(0.0, 1.4, 1.2);
    let truth = SlipControl::new(0.18, 3500.0, 5200.0);
    let goal = apex_map(&params, &slip, &apex, &truth, 0.0).expect("a hop");
    let ball = hop_dynamics::deadbeat(&params, &apex, &goal, 0.4).expect("ball control");
    let start = from_ball(&params, &slip, &apex, &ball);
    let options = DeadbeatOptions::default();
    let mut group = c.benchmark_group("slip");
    group.bench_function("apex_map", |b| {
        b.iter(|| apex_map(&params, &slip, black_box(&apex), black_box(&truth), 0.0))
    });
    group.bench_function("deadbeat_solve", |b| {
        b.iter(|| {
            solve(
                &params,
                &slip,
                black_box(&apex),
                black_box(&goal),
                0.0,
                &start,
                &options,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, deadbeat);
criterion_main!(benches);
