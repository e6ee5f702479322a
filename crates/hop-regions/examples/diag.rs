use hop_dynamics::{Apex, Params, Vector2};
use hop_regions::*;
use hop_terrain::{PieceSpec, Surface, Terrain};

fn main() {
    let params = Params::default();
    let terrain = Terrain::new(&[PieceSpec {
        start: 0.0,
        end: 4.0,
        height: 0.0,
        surface: Surface::Ground,
    }])
    .unwrap();
    let model = Model::new(params, &terrain);
    let generated = generate(&model, &GenerationParams::default()).unwrap();
    let p = generated
        .policies
        .iter()
        .find(|p| p.name() == "s8.fb.e0")
        .unwrap();
    let goal = Apex {
        y: 1.6204922521481528,
        z: 0.47592644574595666,
        yd: -1.7622687138192312,
    };
    let g = 9.81;
    let s = (2.0 * g * (goal.z - p.surface_height())).sqrt();
    let ly = goal.y - goal.yd * s / g;
    println!("liftoff y {ly} range {:?}", p.liftoff_range());
    let vp = Vector2::new(goal.yd, s);
    let set = p.touchdowns();
    for (kb, inside) in [(p.controls().k.hi, false), (p.controls().k.lo, true)] {
        let c = (kb - 1.0) / (2.0 * kb);
        let r = (c * c + 1.0 / kb).sqrt();
        let centre = Vector2::new(c * vp.x, -c * vp.y);
        println!(
            "k={kb} min {} max {} need r {}",
            set.min_distance(centre),
            set.max_distance(centre),
            r * vp.length()
        );
        let _ = inside;
    }
    // brute force k over dense S
    let (vy, w) = (
        set.speed_range().unwrap(),
        set.downward_speed_range().unwrap(),
    );
    let (mut kmin, mut kmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut arg = (Vector2::ZERO, Vector2::ZERO);
    for i in 0..=2000 {
        for j in 0..=2000 {
            let v = Vector2::new(vy.lerp(i as f64 / 2000.0), w.lerp(j as f64 / 2000.0));
            if !set.contains(v) {
                continue;
            }
            let (k, _) = hop_dynamics::map::bounce_for(Vector2::new(v.x, -v.y), vp).unwrap();
            if k < kmin {
                kmin = k;
                arg.0 = v;
            }
            if k > kmax {
                kmax = k;
                arg.1 = v;
            }
        }
    }
    println!("brute k range [{kmin}, {kmax}] at {:?}", arg);
    println!("goal_contains {}", p.goal_contains(&model, &goal));
    println!("sets {:?} energy {:?}", set, p.energy());
}
