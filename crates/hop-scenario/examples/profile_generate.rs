//! Loads a scenario and generates its policies once, printing the count, the time and a checksum
//! of the policies (a target for `valgrind --tool=callgrind`): `cargo run --release -p
//! hop-scenario --example profile_generate -- scenarios/long-1km.ron`.

use std::time::Instant;

use hop_regions::{Model, generate};

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or("scenarios/fig9.ron".into());
    let text = std::fs::read_to_string(&path).expect("read the scenario");
    let scenario = hop_scenario::load(&path, &text).expect("a valid scenario");
    let model = Model::new(scenario.params, &scenario.sensed);
    let t = Instant::now();
    let policies = generate(&model, &scenario.generation)
        .expect("generation")
        .policies;
    let elapsed = t.elapsed().as_secs_f64();
    let checksum = policies.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, p| {
        let mut words = vec![p.id() as u64, u64::from(p.goal_is_exact())];
        for b in [p.domain_box(), p.goal_box()].into_iter().flatten() {
            for i in [b.y, b.z, b.yd] {
                words.extend([i.lo.to_bits(), i.hi.to_bits()]);
            }
        }
        words
            .iter()
            .fold(h, |h, &x| (h ^ x).wrapping_mul(0x0100_0000_01b3))
    });
    println!(
        "{path}: {} policies generated in {:.1} ms (policy checksum {checksum:016x})",
        policies.len(),
        elapsed * 1e3
    );
}
