//! Shared fixtures: a small hand-made terrain, its policies and a few runs.

use std::sync::OnceLock;

use hop_dynamics::{Apex, Control, Params};
use hop_regions::{Generated, GenerationParams, Model, generate};
use hop_sim::{Command, Disturbances, FnController, ReplayController, Run, SimConfig, simulate};
use hop_terrain::{PieceSpec, Surface, Terrain};

pub fn ground(start: f64, end: f64, height: f64) -> PieceSpec {
    PieceSpec {
        start,
        end,
        height,
        surface: Surface::Ground,
    }
}

/// Ground `[0, 1.1]` at 0 (4 sections and a 0.1 m remainder), a gap `[1.1, 1.5]`, ground
/// `[1.5, 2.5]` at 0.2 (4 sections).
pub fn terrain() -> Terrain {
    Terrain::new(&[ground(0.0, 1.1, 0.0), ground(1.5, 2.5, 0.2)]).unwrap()
}

/// The same map with the first piece 0.15 m higher (what the robot really meets).
pub fn other_terrain() -> Terrain {
    Terrain::new(&[ground(0.0, 1.1, 0.15), ground(1.5, 2.5, 0.2)]).unwrap()
}

pub struct Fixture {
    pub params: Params,
    pub terrain: Terrain,
    pub model: Model,
    pub generated: Generated,
}

pub fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let params = Params::default();
        let terrain = terrain();
        let model = Model::new(params, &terrain);
        let generated = generate(&model, &GenerationParams::default()).unwrap();
        Fixture {
            params,
            terrain,
            model,
            generated,
        }
    })
}

pub const START: Apex = Apex::new(0.3, 1.0, 0.0);
pub const GOAL: Apex = Apex::new(2.0, 1.0, 0.0);

fn config() -> SimConfig {
    SimConfig {
        goal: GOAL,
        max_hops: 10,
        ..SimConfig::default()
    }
}

/// Three symmetric hops in place, then no more controls: ends as `no_policy`.
pub fn open_loop_run() -> Run {
    let f = fixture();
    let mut c = ReplayController::new(vec![Control::new(1.0, 0.0, 0.0); 3]);
    simulate(
        &f.params,
        &f.terrain,
        START,
        &mut c,
        &Disturbances::default(),
        &config(),
    )
}

/// Hops in place labelled with the first policy whose domain holds the measured apex, 4 hops
/// (out of hops).
pub fn labelled_run() -> Run {
    let f = fixture();
    let policies = &f.generated.policies;
    let mut c = FnController(|x: &Apex| {
        let p = policies.iter().find(|p| p.domain_contains(&f.model, x))?;
        Some(Command::with_policy(Control::SYMMETRIC, p.id()))
    });
    let config = SimConfig {
        max_hops: 4,
        ..config()
    };
    simulate(
        &f.params,
        &f.terrain,
        START,
        &mut c,
        &Disturbances::default(),
        &config,
    )
}

/// Falls straight into the gap: crashes on the hole's floor.
pub fn crash_run() -> Run {
    let f = fixture();
    let mut c = ReplayController::new(vec![Control::SYMMETRIC; 3]);
    simulate(
        &f.params,
        &f.terrain,
        Apex::new(1.3, 1.0, 0.0),
        &mut c,
        &Disturbances::default(),
        &config(),
    )
}

/// A tiny checker: the document starts with `<svg`, every tag is closed in order, and it ends
/// with `</svg>`. Returns the number of start tags per element name.
pub fn check_svg(svg: &str) -> std::collections::BTreeMap<String, usize> {
    assert!(
        svg.starts_with("<svg"),
        "does not start with <svg: {:?}",
        &svg[..svg.len().min(40)]
    );
    assert!(
        svg.trim_end().ends_with("</svg>"),
        "does not end with </svg>"
    );
    let mut stack: Vec<String> = Vec::new();
    let mut counts = std::collections::BTreeMap::new();
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        let close = rest[open..].find('>').expect("unterminated tag") + open;
        let tag = &rest[open + 1..close];
        assert!(!tag.contains('<'), "'<' inside a tag: {tag}");
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack
                .pop()
                .unwrap_or_else(|| panic!("closing {name} with nothing open"));
            assert_eq!(top, name.trim(), "mismatched closing tag");
        } else if !tag.starts_with('?') && !tag.starts_with('!') {
            let name: String = tag
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != '/')
                .collect();
            *counts.entry(name.clone()).or_insert(0) += 1;
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
        rest = &rest[close + 1..];
    }
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    counts
}
