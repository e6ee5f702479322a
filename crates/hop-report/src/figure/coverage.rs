//! Coverage figures: the paper's Fig. 5 (a cross section of the union of all domains at one
//! speed) and Figs. 4 and 6 as small multiples over several speeds.

use hop_dynamics::{Interval, Real};
use hop_regions::{Model, Policy};
use hop_terrain::{Surface, Terrain};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{
    self, DOMAIN, FONT, GOAL, GROUND_FILL, GROUND_LINE, Glyph, HOLE_FILL, VIRTUAL_LINE, View,
    draw_axes, draw_legend, draw_outline, draw_rects, draw_terrain_fill, ensure_fonts,
};
use crate::raster::{Grid, Raster, union_rasters};
use crate::{Error, Result};

/// Columns of the coverage grid.
pub const COVERAGE_COLUMNS: usize = 600;
/// Rows of the coverage grid.
pub const COVERAGE_ROWS: usize = 250;

/// Most speeds (panels) one call draws.
pub const MAX_SPEEDS: usize = 32;

const WIDTH: u32 = 1600;
const LEGEND_WIDTH: u32 = 300;

/// Covered area of one speed slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceCoverage {
    /// Apex speed of the slice, m/s.
    pub speed: Real,
    /// Area of `D_g` (union of the domains) in the `(y, z)` plane, m^2.
    pub domain_area: Real,
    /// Area of `G_g = D_g ∩ (∪ G_f)`, m^2.
    pub goal_area: Real,
}

/// The three coverage figures (SVG documents) and the covered areas.
#[derive(Debug, Clone, PartialEq)]
pub struct Coverage {
    /// Fig. 5: `D_g` at the first speed.
    pub domain_slice: String,
    /// Fig. 4 as small multiples: `D_g` at every speed.
    pub domains: String,
    /// Fig. 6 as small multiples: `G_g` at every speed (over `D_g`, drawn faint).
    pub goals: String,
    /// Covered areas, one per speed, by increasing speed.
    pub slices: Vec<SliceCoverage>,
}

/// The grid of the coverage rasters: the map (padded by 0.5 m) times the heights from the
/// lowest virtual surface to the top of the highest domain box.
fn coverage_grid(model: &Model, policies: &[Policy], actual: &Terrain) -> Option<Grid> {
    let (a0, a1) = actual.extent();
    let (m0, m1) = model.surface().extent();
    let y = Interval::new(a0.min(m0) - 0.5, a1.max(m1) + 0.5);
    let (v_lo, v_hi) = common::ground_range(model.surface());
    let top = policies
        .iter()
        .filter_map(|p| p.domain_box())
        .map(|b| b.z.hi)
        .filter(|z| z.is_finite())
        .fold(v_hi + 0.5, Real::max)
        .min(v_hi + 10.0);
    Grid::new(y, Interval::new(v_lo, top), COVERAGE_COLUMNS, COVERAGE_ROWS)
}

/// Draws the coverage figures over the `speeds` (the first one is Fig. 5's; the caller passes
/// e.g. `[1, -2, -1, 0, 2]` or `[-2, -1, 0, 1, 2]`).
///
/// Membership is the exact `domain_contains` / `goal_contains` of the policies at the centre of
/// every cell of a 600 x 250 grid; policies are indexed by the grid columns their boxes cover,
/// so a cell tests only the few policies that can hold it. The actual ground is drawn under the
/// regions, the model's virtual surface as a thin line.
pub fn coverage_figures(
    model: &Model,
    policies: &[Policy],
    actual: &Terrain,
    speeds: &[Real],
) -> Result<Coverage> {
    ensure_fonts()?;
    if speeds.is_empty() {
        return Err(Error::InvalidInput("no apex speed given".to_string()));
    }
    if speeds.len() > MAX_SPEEDS {
        return Err(Error::InvalidInput(format!(
            "{} apex speeds given, at most {MAX_SPEEDS} panels are drawn",
            speeds.len()
        )));
    }
    if let Some(s) = speeds.iter().find(|s| !s.is_finite()) {
        return Err(Error::InvalidInput(format!("apex speed {s} is not finite")));
    }
    let grid = coverage_grid(model, policies, actual)
        .ok_or_else(|| Error::InvalidInput("the coverage grid is empty".to_string()))?;
    let rasters: Vec<(Real, Raster, Raster)> = speeds
        .iter()
        .map(|&s| {
            let (d, g) = union_rasters(model, policies, &grid, s);
            (s, d, g)
        })
        .collect();
    // Fig. 5 is the first speed given; the small multiples (Figs. 4 and 6) and the table go by
    // increasing speed.
    let mut by_speed: Vec<&(Real, Raster, Raster)> = rasters.iter().collect();
    by_speed.sort_by(|a, b| a.0.total_cmp(&b.0));
    let slices = by_speed
        .iter()
        .map(|(s, d, g)| SliceCoverage {
            speed: *s,
            domain_area: d.area(),
            goal_area: g.area(),
        })
        .collect();

    let l0 = model.params().leg_length();
    let sensed = model.surface().raised(-l0);
    let view = View {
        y: grid.y_range(),
        z: Interval::new(
            common::view_bottom(&[actual, &sensed]),
            grid.z_range().hi + 0.1,
        ),
    };
    let scene = Scene {
        model,
        actual,
        view,
    };

    let (s0, d0, _) = &rasters[0];
    let domain_slice = scene.draw(
        &format!(
            "Cross section of the global domain D_g at ẏ = {s0:.2} m/s (covered {:.2} m²)",
            d0.area()
        ),
        &[Panel {
            caption: None,
            layers: vec![Layer {
                raster: d0,
                colour: DOMAIN,
                alpha: 0.55,
            }],
        }],
        &[("D_g = ∪ D (union of domains)", DOMAIN, 0.55)],
    )?;
    let domains = scene.draw(
        "Global domain coverage D_g over (y, z) at several apex speeds",
        &by_speed
            .iter()
            .map(|(s, d, _)| Panel {
                caption: Some(format!("ẏ = {s:.2} m/s: covered {:.2} m²", d.area())),
                layers: vec![Layer {
                    raster: d,
                    colour: DOMAIN,
                    alpha: 0.55,
                }],
            })
            .collect::<Vec<_>>(),
        &[("D_g = ∪ D (union of domains)", DOMAIN, 0.55)],
    )?;
    let goals = scene.draw(
        "Global goal coverage G_g = D_g ∩ (∪ G_f) over (y, z) at several apex speeds",
        &by_speed
            .iter()
            .map(|(s, d, g)| Panel {
                caption: Some(format!(
                    "ẏ = {s:.2} m/s: G_g {:.2} m², D_g {:.2} m²",
                    g.area(),
                    d.area()
                )),
                layers: vec![
                    Layer {
                        raster: d,
                        colour: DOMAIN,
                        alpha: 0.18,
                    },
                    Layer {
                        raster: g,
                        colour: GOAL,
                        alpha: 0.6,
                    },
                ],
            })
            .collect::<Vec<_>>(),
        &[
            ("D_g (union of domains)", DOMAIN, 0.18),
            ("G_g = D_g ∩ (∪ G_f)", GOAL, 0.6),
        ],
    )?;
    Ok(Coverage {
        domain_slice,
        domains,
        goals,
        slices,
    })
}

struct Layer<'a> {
    raster: &'a Raster,
    colour: RGBColor,
    alpha: f64,
}

struct Panel<'a> {
    caption: Option<String>,
    layers: Vec<Layer<'a>>,
}

struct Scene<'a> {
    model: &'a Model,
    actual: &'a Terrain,
    view: View,
}

impl Scene<'_> {
    /// One figure: a title, the panels stacked top-down, the legend on the right.
    fn draw(
        &self,
        title: &str,
        panels: &[Panel<'_>],
        regions: &[(&str, RGBColor, f64)],
    ) -> Result<String> {
        let view = &self.view;
        let plot_width = (WIDTH - LEGEND_WIDTH) as Real - 24.0 - 62.0;
        let ppm = plot_width / view.y.width();
        let single = panels.len() == 1;
        let (lo, hi) = if single {
            (320.0, 800.0)
        } else {
            (200.0, 420.0)
        };
        let plot_height = (view.z.width() * ppm).clamp(lo, hi);
        let caption = if single { 0.0 } else { 30.0 };
        let panel_height = plot_height + 24.0 + 48.0 + caption;
        let title_height = 50u32;
        let height = title_height + (panel_height * panels.len() as Real).round() as u32;

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE).map_err(Error::draw)?;
            let (title_area, body) = root.split_vertically(title_height);
            title_area
                .draw(&Text::new(
                    title.to_string(),
                    (WIDTH as i32 / 2, title_height as i32 / 2 + 4),
                    (FONT, 24)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))
                .map_err(Error::draw)?;
            let (plots, legend_area) = body.split_horizontally(WIDTH - LEGEND_WIDTH);
            let areas = plots.split_evenly((panels.len(), 1));
            for (panel, area) in panels.iter().zip(areas.iter()) {
                self.draw_panel(area, panel)?;
            }
            let mut entries: Vec<(String, Glyph)> =
                vec![("actual ground".into(), Glyph::Fill(GROUND_FILL, 1.0))];
            if self
                .actual
                .pieces()
                .iter()
                .any(|p| p.surface == Surface::Hole)
            {
                entries.push(("hole (no foothold)".into(), Glyph::Fill(HOLE_FILL, 1.0)));
            }
            entries.push((
                "virtual surface (sensed + l0)".into(),
                Glyph::Line(VIRTUAL_LINE, 1),
            ));
            for (label, colour, alpha) in regions {
                entries.push((
                    label.to_string(),
                    Glyph::Fill(*colour, (alpha * 1.3).min(1.0)),
                ));
            }
            draw_legend(&legend_area, 12, &entries)?;
            root.present().map_err(Error::draw)?;
        }
        Ok(svg)
    }

    fn draw_panel(
        &self,
        area: &DrawingArea<SVGBackend<'_>, Shift>,
        panel: &Panel<'_>,
    ) -> Result<()> {
        let view = &self.view;
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(62);
        if let Some(c) = &panel.caption {
            builder.caption(c, (FONT, 18));
        }
        let mut chart = builder
            .build_cartesian_2d(view.y.lo..view.y.hi, view.z.lo..view.z.hi)
            .map_err(Error::draw)?;
        draw_axes(&mut chart, 6)?;
        draw_terrain_fill(&mut chart, self.actual, view)?;
        draw_outline(&mut chart, self.actual, view, GROUND_LINE.stroke_width(2))?;
        let virtual_lines = common::ground_lines(self.model.surface(), 0.0);
        common::draw_lines(
            &mut chart,
            &virtual_lines,
            view,
            VIRTUAL_LINE.stroke_width(1),
        )?;
        for layer in &panel.layers {
            draw_rects(
                &mut chart,
                &layer.raster.rects,
                view,
                layer.colour,
                layer.alpha,
            )?;
        }
        Ok(())
    }
}
