//! Run figures: the paper's Figs. 7-9.

use hop_dynamics::{Apex, Interval, Real, Vector2};
use hop_regions::{Model, Policy};
use hop_sim::Run;
use hop_terrain::{Surface, Terrain};
use plotters::prelude::*;

use super::common::{
    self, DOMAIN, FONT, GOAL, GROUND_FILL, GROUND_LINE, Glyph, HOLE_FILL, SENSED_LINE,
    VIRTUAL_LINE, View, draw_axes, draw_legend, draw_outline, draw_rects, draw_terrain_fill,
    ensure_fonts, trajectory_colour,
};
use crate::raster::{CROSS_SECTION_CELL, Rect, domain_raster, goal_raster};
use crate::{Error, Result};

/// Width of a run figure, px.
const WIDTH: u32 = 1600;
/// Width of the legend panel on the right, px.
const LEGEND_WIDTH: u32 = 300;
/// Opacity of the cross-section fills.
const REGION_ALPHA: f64 = 0.28;

/// One trajectory to draw.
#[derive(Debug, Clone, Copy)]
pub struct Trajectory<'a> {
    /// Legend label; `reactive` is drawn blue, `open_loop` red, `ideal` green.
    pub label: &'a str,
    /// The `(y, z)` path of the body.
    pub path: &'a [Vector2],
    /// Where it crashed on the real terrain (`hop_sim::Outcome::crash_contact`), marked with an
    /// X; a leg is drawn to it from the path's last point when they differ.
    pub crash: Option<Vector2>,
    /// Apexes `(y, z)` from which the SLIP gait made a recovery hop, ringed (empty for none).
    pub recoveries: &'a [Vector2],
}

/// The regions drawn at one apex: the active policy's domain and the previous policy's feasible
/// goal set, both cut at the apex's measured speed.
#[derive(Debug, Clone, Copy)]
pub struct CrossSection<'a> {
    /// Apex speed of the cut, m/s.
    pub speed: Real,
    /// The active policy (its domain `D` is drawn green).
    pub domain: &'a Policy,
    /// The previously active policy (its feasible goal set `G_f` is drawn red).
    pub previous_goal: Option<&'a Policy>,
}

/// Everything a run figure shows.
#[derive(Debug, Clone)]
pub struct RunFigure<'a> {
    /// Title over the plot.
    pub title: String,
    /// The planner's model (the policies' sets are tested against it).
    pub model: &'a Model,
    /// The actual ground (real heights), drawn filled.
    pub actual: &'a Terrain,
    /// The ground the planner sensed (real heights), drawn dashed when it differs.
    pub sensed: &'a Terrain,
    /// The map a mapping run ended with (real heights), drawn dashed in the mapping run's colour
    /// where it differs from the actual ground (`None`: no mapping run).
    pub learned: Option<&'a Terrain>,
    /// Leg rest length `l0`: the thin line is the actual ground raised by it (where the body
    /// bounces).
    pub leg_length: Real,
    /// Trajectories, drawn in order.
    pub trajectories: Vec<Trajectory<'a>>,
    /// Cross sections, one per apex of the reactive run.
    pub cross_sections: Vec<CrossSection<'a>>,
    /// Start apex (black dot).
    pub start: Apex,
    /// Goal apex (yellow triangle).
    pub goal: Apex,
}

/// The cross sections of a run: at every apex whose command names a policy (by id into
/// `policies`), that policy's domain and the previous apex's policy's goal set, cut at the
/// apex's *measured* speed (what the controller tested).
pub fn cross_sections_for_run<'a>(run: &Run, policies: &'a [Policy]) -> Vec<CrossSection<'a>> {
    let find = |id: usize| {
        policies
            .get(id)
            .filter(|p| p.id() == id)
            .or_else(|| policies.iter().find(|p| p.id() == id))
    };
    let mut previous: Option<&'a Policy> = None;
    let mut out = Vec::new();
    for record in &run.apexes {
        let active = record.command.and_then(|c| c.policy).and_then(find);
        if let Some(domain) = active {
            out.push(CrossSection {
                speed: record.measured.yd,
                domain,
                previous_goal: previous,
            });
        }
        previous = active;
    }
    out
}

/// Finite `(y, z)` of a point.
fn finite(v: Vector2) -> Option<(Real, Real)> {
    (v.x.is_finite() && v.y.is_finite()).then_some((v.x, v.y))
}

/// The visible rectangle: the map and everything drawn on it, with margins.
fn view_of(fig: &RunFigure<'_>, l0: Real) -> View {
    let (e0, e1) = fig.actual.extent();
    let (s0, s1) = fig.sensed.extent();
    let (map_lo, map_hi) = (e0.min(s0), e1.max(s1));
    let (_, g_hi) = common::ground_range(fig.actual);
    let (_, sg_hi) = common::ground_range(fig.sensed);
    let mut y = Interval::new(map_lo, map_hi);
    let mut z_lo = common::view_bottom(&[fig.actual, fig.sensed]);
    let mut z_hi = g_hi.max(sg_hi) + l0 + 0.2;
    let mut include = |(py, pz): (Real, Real)| {
        y = y.hull(&Interval::new(py, py));
        z_hi = z_hi.max(pz);
    };
    for t in &fig.trajectories {
        t.path
            .iter()
            .copied()
            .filter_map(finite)
            .for_each(&mut include);
    }
    for a in [fig.start, fig.goal] {
        if a.y.is_finite() && a.z.is_finite() {
            include((a.y, a.z));
        }
    }
    for t in &fig.trajectories {
        if let Some((_, cz)) = t.crash.and_then(finite) {
            z_lo = z_lo.min(cz - 0.15);
        }
    }
    // Keep runaway paths from squashing the map.
    let y = Interval::new(y.lo.max(map_lo - 3.0) - 0.2, y.hi.min(map_hi + 3.0) + 0.2);
    let z_hi = z_hi.min(g_hi.max(sg_hi) + l0 + 8.0) + 0.25;
    View {
        y,
        z: Interval::new(z_lo, z_hi),
    }
}

/// Draws a run figure (the paper's Figs. 7-9) as an SVG document.
///
/// Layers, bottom to top: the actual ground (filled grey, holes dark), its outline, the sensed
/// ground (dashed, only when it differs), the virtual surface (actual ground raised by
/// `leg_length`, thin), the cross sections (domain green, previous feasible goal red, both
/// translucent), the trajectories, the start and goal markers and the crash crosses. The legend
/// stands in a panel on the right. Axes are in metres with equal scales where the height allows.
pub fn run_figure(fig: &RunFigure<'_>) -> Result<String> {
    run_figure_with_legs(fig, &[])
}

/// The SLIP's leg at every touchdown and liftoff of `run`, as `[foot, body]` segments (empty for
/// a ball run). The stance arcs themselves are part of the run's path.
pub fn slip_legs(run: &Run) -> Vec<[Vector2; 2]> {
    run.apexes
        .iter()
        .filter_map(|r| r.slip.as_ref().map(|s| (r, s)))
        .flat_map(|(r, s)| {
            let touchdown = r.touchdown.map(|b| [s.foot, b]);
            let liftoff = r.liftoff.map(|b| [s.foot, b]);
            touchdown.into_iter().chain(liftoff)
        })
        .collect()
}

/// The apexes `(y, z)` of `run` from which the SLIP gait made a recovery hop
/// (`hop_sim::SlipCommand::recovery`), for [`Trajectory::recoveries`].
pub fn recovery_apexes(run: &Run) -> Vec<Vector2> {
    run.apexes
        .iter()
        .filter(|r| r.command.and_then(|c| c.slip).is_some_and(|s| s.recovery))
        .map(|r| Vector2::new(r.state.y, r.state.z))
        .collect()
}

/// [`run_figure`] with the SLIP's legs drawn (thin black, foot dotted): see [`slip_legs`].
pub fn run_figure_with_legs(fig: &RunFigure<'_>, legs: &[[Vector2; 2]]) -> Result<String> {
    ensure_fonts()?;
    let l0 = fig.leg_length;
    if !(l0.is_finite() && l0 >= 0.0) {
        return Err(Error::InvalidInput(format!(
            "leg length must be finite and non-negative, got {l0}"
        )));
    }
    let view = view_of(fig, l0);

    // Rasterise the cross sections first (pure computation).
    let mut domains: Vec<Rect> = Vec::new();
    let mut goals: Vec<Rect> = Vec::new();
    for cs in &fig.cross_sections {
        if !cs.speed.is_finite() {
            continue;
        }
        if let Some(r) = domain_raster(fig.model, cs.domain, cs.speed, CROSS_SECTION_CELL) {
            domains.extend(r.rects);
        }
        let previous = cs
            .previous_goal
            .and_then(|prev| goal_raster(fig.model, prev, cs.speed, CROSS_SECTION_CELL));
        if let Some(r) = previous {
            goals.extend(r.rects);
        }
    }

    // Size: equal scales on both axes, the plot height clamped to a readable range.
    let plot_width = (WIDTH - LEGEND_WIDTH) as Real - 24.0 - 62.0;
    let ppm = plot_width / view.y.width();
    let plot_height = (view.z.width() * ppm).clamp(320.0, 900.0);
    let height = (plot_height + 24.0 + 48.0 + 44.0).round() as u32;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(Error::draw)?;
        let (plot_area, legend_area) = root.split_horizontally(WIDTH - LEGEND_WIDTH);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(
                &fig.title,
                (
                    FONT,
                    common::caption_size(&fig.title, WIDTH - LEGEND_WIDTH, 24),
                ),
            )
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(62)
            .build_cartesian_2d(view.y.lo..view.y.hi, view.z.lo..view.z.hi)
            .map_err(Error::draw)?;
        draw_axes(&mut chart, 8)?;

        draw_terrain_fill(&mut chart, fig.actual, &view)?;
        draw_outline(&mut chart, fig.actual, &view, GROUND_LINE.stroke_width(2))?;
        let sensed_differs = common::differs(fig.actual, fig.sensed);
        if sensed_differs {
            let lines = common::differing_outline(fig.actual, fig.sensed);
            common::draw_dashed(&mut chart, &lines, &view, SENSED_LINE.stroke_width(2))?;
            // The planner's virtual surface: the sensed ground raised by l0.
            let sensed_virtual = common::ground_lines(fig.sensed, l0);
            common::draw_dashed(
                &mut chart,
                &sensed_virtual,
                &view,
                SENSED_LINE.stroke_width(1),
            )?;
        }
        // What the mapping run's map still had wrong at the end (in the mapping colour;
        // stretches under a micrometre, round-off of piece ends, left out: an outline runs left
        // to right, so its extent is from its first point to its last).
        let learned = fig
            .learned
            .map(|m| {
                let mut lines = common::differing_outline(fig.actual, m);
                lines.retain(|line| {
                    line.first()
                        .zip(line.last())
                        .is_some_and(|(a, b)| b.0 - a.0 > 1e-6)
                });
                lines
            })
            .filter(|lines| !lines.is_empty())
            .map(|lines| (lines, trajectory_colour("mapping", 0)));
        if let Some((lines, colour)) = &learned {
            common::draw_dashed(&mut chart, lines, &view, colour.stroke_width(2))?;
        }
        let virtual_lines = common::ground_lines(fig.actual, l0);
        common::draw_lines(
            &mut chart,
            &virtual_lines,
            &view,
            VIRTUAL_LINE.stroke_width(1),
        )?;
        draw_rects(&mut chart, &domains, &view, DOMAIN, REGION_ALPHA)?;
        draw_rects(&mut chart, &goals, &view, GOAL, REGION_ALPHA)?;

        let mut entries: Vec<(String, Glyph)> =
            vec![("actual ground".into(), Glyph::Fill(GROUND_FILL, 1.0))];
        let holes = fig
            .actual
            .pieces()
            .iter()
            .any(|p| p.surface == Surface::Hole && p.end > view.y.lo && p.start < view.y.hi);
        if holes {
            entries.push(("hole (no foothold)".into(), Glyph::Fill(HOLE_FILL, 1.0)));
        }
        if sensed_differs {
            entries.push(("sensed ground".into(), Glyph::Dashed(SENSED_LINE, 2)));
            entries.push((
                "sensed virtual surface".into(),
                Glyph::Dashed(SENSED_LINE, 1),
            ));
        }
        if let Some((_, colour)) = learned {
            entries.push(("mapping's map at the end".into(), Glyph::Dashed(colour, 2)));
        }
        entries.push((
            "virtual surface (ground + l0)".into(),
            Glyph::Line(VIRTUAL_LINE, 1),
        ));

        for (i, t) in fig.trajectories.iter().enumerate() {
            let colour = trajectory_colour(t.label, i);
            let points: Vec<(Real, Real)> = t.path.iter().map(|v| (v.x, v.y)).collect();
            for piece in view.clip_polyline(&points) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        piece,
                        colour.stroke_width(2),
                    )))
                    .map_err(Error::draw)?;
            }
            // One legend entry per label (a study draws many runs of each controller).
            if !entries.iter().any(|(label, _)| label == t.label) {
                entries.push((t.label.to_string(), Glyph::Line(colour, 3)));
            }
        }
        if !domains.is_empty() {
            entries.push(("domain D (active policy)".into(), Glyph::Fill(DOMAIN, 0.45)));
        }
        if !goals.is_empty() {
            entries.push((
                "goal set G_f (previous policy)".into(),
                Glyph::Fill(GOAL, 0.45),
            ));
        }

        let start_colour = BLACK;
        let goal_colour = RGBColor(240, 170, 0);
        if view.contains(fig.start.y, fig.start.z) {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (fig.start.y, fig.start.z),
                    6,
                    start_colour.filled(),
                )))
                .map_err(Error::draw)?;
        }
        entries.push((
            format!("start (ẏ = {:.2} m/s)", fig.start.yd),
            Glyph::Circle(start_colour),
        ));
        if view.contains(fig.goal.y, fig.goal.z) {
            // A black rim under the marker, then the marker in its legend's colour on top (a
            // stroked outline drawn over it hid the fill).
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (fig.goal.y, fig.goal.z),
                    11,
                    BLACK.filled(),
                )))
                .map_err(Error::draw)?;
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (fig.goal.y, fig.goal.z),
                    8,
                    goal_colour.filled(),
                )))
                .map_err(Error::draw)?;
        }
        entries.push((
            format!("goal (ẏ = {:.2} m/s)", fig.goal.yd),
            Glyph::Triangle(goal_colour),
        ));
        if !legs.is_empty() {
            let leg_colour = RGBColor(30, 30, 30);
            for [foot, body] in legs {
                let points = [(foot.x, foot.y), (body.x, body.y)];
                for piece in view.clip_polyline(&points) {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            piece,
                            leg_colour.stroke_width(1),
                        )))
                        .map_err(Error::draw)?;
                }
                if view.contains(foot.x, foot.y) {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            (foot.x, foot.y),
                            3,
                            leg_colour.filled(),
                        )))
                        .map_err(Error::draw)?;
                }
            }
            entries.push((
                "SLIP leg at touchdown, liftoff".into(),
                Glyph::Line(leg_colour, 1),
            ));
        }
        let rings: Vec<(Real, Real)> = fig
            .trajectories
            .iter()
            .flat_map(|t| t.recoveries.iter().copied().filter_map(finite))
            .filter(|&(y, z)| view.contains(y, z))
            .collect();
        if !rings.is_empty() {
            chart
                .draw_series(
                    rings
                        .iter()
                        .map(|&p| Circle::new(p, 8, BLACK.stroke_width(2))),
                )
                .map_err(Error::draw)?;
            entries.push(("recovery hop from this apex".into(), Glyph::Ring(BLACK)));
        }
        let crashes: Vec<(Real, Real)> = fig
            .trajectories
            .iter()
            .filter_map(|t| t.crash.and_then(finite))
            .filter(|&(y, z)| view.contains(y, z))
            .collect();
        // The leg at the crash: from where the body was (the path's end) to the contact.
        let crash_legs: Vec<[(Real, Real); 2]> = fig
            .trajectories
            .iter()
            .filter_map(|t| {
                let contact = t.crash.and_then(finite)?;
                let body = t.path.last().copied().and_then(finite)?;
                (body != contact && view.contains(body.0, body.1)).then_some([body, contact])
            })
            .collect();
        if !crash_legs.is_empty() {
            chart
                .draw_series(
                    crash_legs
                        .iter()
                        .map(|leg| PathElement::new(leg.to_vec(), BLACK.stroke_width(2))),
                )
                .map_err(Error::draw)?;
        }
        if !crashes.is_empty() {
            chart
                .draw_series(
                    crashes
                        .iter()
                        .map(|&p| Cross::new(p, 9, BLACK.stroke_width(3))),
                )
                .map_err(Error::draw)?;
            entries.push(("crash at the foot (leg drawn)".into(), Glyph::Cross(BLACK)));
        }
        draw_legend(&legend_area, 56, &entries)?;
        root.present().map_err(Error::draw)?;
    }
    Ok(svg)
}
