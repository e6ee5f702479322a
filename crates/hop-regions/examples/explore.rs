use hop_dynamics::{Apex, Params};
use hop_regions::*;
use hop_terrain::{PieceSpec, Surface, Terrain};
use rand::SeedableRng;

fn main() {
    let params = Params::default();
    let g = |s, e, h| PieceSpec {
        start: s,
        end: e,
        height: h,
        surface: Surface::Ground,
    };
    let terrain = Terrain::new(&[g(0.0, 2.0, 0.0), g(2.0, 3.0, 0.5), g(3.0, 5.0, 0.0)]).unwrap();
    let model = Model::new(params, &terrain);
    let generated = generate(&model, &GenerationParams::default()).unwrap();
    println!(
        "{} policies, {} sections",
        generated.policies.len(),
        generated.sections.len()
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    for p in generated
        .policies
        .iter()
        .filter(|p| p.section().index == 3 || p.section().index == 9)
    {
        let n = 2000;
        let dbox = p.domain_box();
        let gbox = p.goal_box();
        let mut dacc = 0;
        let mut gacc = 0;
        let mut viol = 0;
        let mut goals = vec![];
        for _ in 0..n {
            if let Some(b) = gbox {
                let x = b.at([
                    rand::Rng::random(&mut rng),
                    rand::Rng::random(&mut rng),
                    rand::Rng::random(&mut rng),
                ]);
                if p.goal_contains(&model, &x) {
                    gacc += 1;
                    goals.push(x);
                }
            }
            if let Some(b) = dbox {
                let x = b.at([
                    rand::Rng::random(&mut rng),
                    rand::Rng::random(&mut rng),
                    rand::Rng::random(&mut rng),
                ]);
                if p.domain_contains(&model, &x) {
                    dacc += 1;
                    for gl in goals.iter().take(20) {
                        let u = p.control(&model, &x, gl).unwrap();
                        let ok = p.controls().contains_with(&u, 1e-9);
                        let nx = model_step(&params, p, &x, &u).unwrap();
                        if !ok || nx.max_abs_diff(gl) > 1e-9 {
                            viol += 1;
                            if viol < 3 {
                                println!("  viol {:?} -> {:?} u={:?}", x, gl, u);
                            }
                        }
                    }
                }
            }
        }
        println!(
            "{:12} exact={} dom_acc={:.3} goal_acc={:.3} viol={} gbox={:?}",
            p.name(),
            p.goal_is_exact(),
            dacc as f64 / n as f64,
            gacc as f64 / n as f64,
            viol,
            gbox.map(|b| (b.z.lo, b.z.hi))
        );
    }
    let _ = Apex::default();
}
