//! Exact membership tests of a policy (ns per test) and policy generation for the e2e terrain.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hop_dynamics::{Apex, Interval, Params};
use hop_regions::{Aabb, GenerationParams, Model, Policy, generate};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Half the points inside the set (drawn by `sample`), half uniform in the box grown by half its
/// size on every side (mostly outside).
fn mix(
    b: Aabb,
    rng: &mut ChaCha8Rng,
    n: usize,
    sample: &mut dyn FnMut(&mut ChaCha8Rng) -> Option<Apex>,
) -> Vec<Apex> {
    let grow = |i: Interval| Interval::new(i.lo - 0.5 * i.width(), i.hi + 0.5 * i.width());
    let wide = Aabb {
        y: grow(b.y),
        z: grow(b.z),
        yd: grow(b.yd),
    };
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        if out.len() % 2 == 0 {
            if let Some(x) = sample(rng) {
                out.push(x);
            }
        } else {
            out.push(wide.at([rng.random(), rng.random(), rng.random()]));
        }
    }
    out
}

fn membership(c: &mut Criterion) {
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let policies = generate(&model, &GenerationParams::default())
        .expect("generation")
        .policies;
    // A forward policy of the ideal e2e run, in the middle of the map.
    let p: &Policy = policies
        .iter()
        .find(|p| p.name() == "s14.ff.e2")
        .expect("policy s14.ff.e2");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = 1024;
    let states = mix(p.domain_box().expect("domain box"), &mut rng, n, &mut |r| {
        p.sample_domain(&model, r, 100_000)
    });
    let goals = mix(p.goal_box().expect("goal box"), &mut rng, n, &mut |r| {
        p.sample_goal(&model, r, 100_000)
    });
    let mut group = c.benchmark_group("membership");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("domain_contains", |b| {
        b.iter(|| {
            states
                .iter()
                .filter(|x| p.domain_contains(&model, black_box(x)))
                .count()
        })
    });
    group.bench_function("goal_contains", |b| {
        b.iter(|| {
            goals
                .iter()
                .filter(|x| p.goal_contains(&model, black_box(x)))
                .count()
        })
    });
    group.finish();
}

fn generation(c: &mut Criterion) {
    let model = Model::new(Params::default(), &hop_fixtures::paper_terrain());
    let params = GenerationParams::default();
    c.bench_function("generate_960_policies", |b| {
        b.iter(|| {
            generate(black_box(&model), &params)
                .expect("generation")
                .policies
                .len()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = membership, generation
}
criterion_main!(benches);
