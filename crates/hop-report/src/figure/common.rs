//! What the figures share: the embedded font, colours, the view rectangle and its clipping,
//! the terrain drawing and the side legend.

use std::sync::OnceLock;

use hop_dynamics::{Interval, Real};
use hop_terrain::{Surface, Terrain};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::raster::Rect;
use crate::{Error, Result};

/// The font family every text uses (registered with DejaVu Sans).
pub(crate) const FONT: &str = "sans-serif";

/// Font size of a title over `width` pixels: `max` px, smaller for a long title so that it fits
/// (an average glyph of the sans-serif font is about 0.55 em wide), never under 11 px.
pub(crate) fn caption_size(title: &str, width: u32, max: u32) -> u32 {
    let chars = title.chars().count().max(1) as Real;
    let fitting = (width as Real - 24.0) / (0.55 * chars);
    (fitting.floor() as u32).clamp(11, max.max(11))
}

/// Registers DejaVu Sans as plotters' `sans-serif` family, once (other styles fall back to it).
pub(crate) fn ensure_fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Font(
            "DejaVu Sans was rejected by ab_glyph".to_string(),
        ))
    }
}

pub(crate) const GROUND_FILL: RGBColor = RGBColor(200, 200, 200);
pub(crate) const HOLE_FILL: RGBColor = RGBColor(110, 110, 110);
pub(crate) const GROUND_LINE: RGBColor = RGBColor(40, 40, 40);
pub(crate) const SENSED_LINE: RGBColor = RGBColor(150, 60, 0);
pub(crate) const VIRTUAL_LINE: RGBColor = RGBColor(120, 120, 120);
pub(crate) const DOMAIN: RGBColor = RGBColor(0, 160, 60);
pub(crate) const GOAL: RGBColor = RGBColor(220, 30, 30);
pub(crate) const BLUE: RGBColor = RGBColor(31, 100, 200);
pub(crate) const RED: RGBColor = RGBColor(214, 39, 40);
pub(crate) const GREEN: RGBColor = RGBColor(30, 150, 30);
/// The colours of a distribution figure's settings, in order (residuals, slice scans).
pub(crate) const SETTINGS: [RGBColor; 4] = [BLUE, RED, GREEN, RGBColor(200, 120, 0)];

/// A chart over `f64` axes drawn into an SVG string.
pub(crate) type SvgChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The plot of a distribution figure (1000 x 600 px, white): `title` over axes `x` by `y`,
/// labelled `x_desc` and `y_desc`, with its mesh drawn.
pub(crate) fn distribution_chart<'a, 'b: 'a>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    (x, y): (std::ops::Range<Real>, std::ops::Range<Real>),
    (x_desc, y_desc): (&str, &str),
) -> Result<SvgChart<'a, 'b>> {
    root.fill(&WHITE).map_err(Error::draw)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, caption_size(title, 1000, 22)))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)
        .map_err(Error::draw)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .draw()
        .map_err(Error::draw)?;
    Ok(chart)
}

/// A thin black reference line through `points` (a tolerance, a target), labelled in the
/// legend.
pub(crate) fn reference_line(
    chart: &mut SvgChart<'_, '_>,
    points: Vec<(Real, Real)>,
    label: String,
) -> Result<()> {
    chart
        .draw_series(LineSeries::new(points, BLACK.stroke_width(1)))
        .map_err(Error::draw)?
        .label(label)
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
    Ok(())
}

/// The framed legend inside the plot of a distribution figure, at `position`.
pub(crate) fn framed_legend<'a, 'b: 'a>(
    chart: &mut SvgChart<'a, 'b>,
    position: SeriesLabelPosition,
) -> Result<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .position(position)
        .draw()
        .map_err(Error::draw)
}

/// Colours of curves that are neither reactive nor open loop.
pub(crate) const PALETTE_EXTRA: [RGBColor; 5] = PALETTE;
const PALETTE: [RGBColor; 5] = [
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Colour of a trajectory by label: `reactive` blue, `open_loop` red, `ideal` green, others
/// from a fixed palette by position.
pub(crate) fn trajectory_colour(label: &str, position: usize) -> RGBColor {
    match label {
        "reactive" => BLUE,
        "open_loop" | "open-loop" => RED,
        "ideal" => GREEN,
        // Pink, where a run figure's fourth trajectory (the mapping run) always was.
        "mapping" => PALETTE[3],
        _ => PALETTE[position % PALETTE.len()],
    }
}

/// The visible rectangle of a chart, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct View {
    pub y: Interval,
    pub z: Interval,
}

impl View {
    /// Clips a rectangle to the view; `None` when outside.
    pub(crate) fn clip_rect(&self, r: &Rect) -> Option<Rect> {
        Some(Rect {
            y: r.y.intersect(&self.y)?,
            z: r.z.intersect(&self.z)?,
        })
    }

    pub(crate) fn contains(&self, y: Real, z: Real) -> bool {
        self.y.contains(y) && self.z.contains(z)
    }

    /// Clips a polyline to the view: the visible pieces, each of at least two points. Non-finite
    /// points break the line.
    pub(crate) fn clip_polyline(&self, points: &[(Real, Real)]) -> Vec<Vec<(Real, Real)>> {
        let mut out: Vec<Vec<(Real, Real)>> = Vec::new();
        let mut current: Vec<(Real, Real)> = Vec::new();
        let flush = |current: &mut Vec<(Real, Real)>, out: &mut Vec<Vec<(Real, Real)>>| {
            if current.len() >= 2 {
                out.push(std::mem::take(current));
            } else {
                current.clear();
            }
        };
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let finite = a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite();
            let clipped = if finite {
                self.clip_segment(a, b)
            } else {
                None
            };
            match clipped {
                Some((p, q)) => {
                    if current.last() != Some(&p) {
                        flush(&mut current, &mut out);
                        current.push(p);
                    }
                    current.push(q);
                }
                None => flush(&mut current, &mut out),
            }
        }
        flush(&mut current, &mut out);
        out
    }

    /// Liang-Barsky clipping of the segment `a b`.
    fn clip_segment(
        &self,
        a: (Real, Real),
        b: (Real, Real),
    ) -> Option<((Real, Real), (Real, Real))> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0: Real = 0.0;
        let mut t1: Real = 1.0;
        let checks = [
            (-dx, a.0 - self.y.lo),
            (dx, self.y.hi - a.0),
            (-dy, a.1 - self.z.lo),
            (dy, self.z.hi - a.1),
        ];
        for (p, q) in checks {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let at = |t: Real| {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                (a.0 + t * dx, a.1 + t * dy)
            }
        };
        Some((at(t0), at(t1)))
    }
}

/// The top outline of a terrain: a step polyline over all its pieces, dropping to `bottom` at
/// both ends of the map.
pub(crate) fn outline(terrain: &Terrain, bottom: Real) -> Vec<(Real, Real)> {
    let pieces = terrain.pieces();
    let mut points = Vec::with_capacity(pieces.len() * 2 + 2);
    if let Some(first) = pieces.first() {
        points.push((first.start, bottom));
    }
    for p in pieces {
        points.push((p.start, p.height));
        points.push((p.end, p.height));
    }
    if let Some(last) = pieces.last() {
        points.push((last.end, bottom));
    }
    points
}

pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The stretches beyond both ends of the map within `y`, with the floor of the hole that lies
/// there (`HOLE_DEPTH` below the lowest piece): where a hopper that leaves the map falls.
fn beyond_map(terrain: &Terrain, y: Interval) -> Vec<hop_terrain::Piece> {
    let (start, end) = terrain.extent();
    [(y.lo, start), (end, y.hi)]
        .into_iter()
        .filter(|(a, b)| a < b)
        .map(|(start, end)| hop_terrain::Piece {
            start,
            end,
            height: terrain.off_map_height(),
            surface: Surface::Hole,
        })
        .collect()
}

/// Fills the terrain under its outline (ground light grey, holes dark grey) within the view,
/// the hole beyond both ends of the map included.
pub(crate) fn draw_terrain_fill(
    chart: &mut Chart<'_, '_>,
    terrain: &Terrain,
    view: &View,
) -> Result<()> {
    let beyond = beyond_map(terrain, view.y);
    let rects: Vec<(Rect, RGBColor)> = terrain
        .pieces()
        .iter()
        .chain(&beyond)
        .filter_map(|p| {
            let r = Rect {
                y: Interval::new(p.start, p.end),
                z: Interval::new(view.z.lo, p.height),
            };
            let colour = match p.surface {
                Surface::Ground => GROUND_FILL,
                Surface::Hole => HOLE_FILL,
            };
            view.clip_rect(&r).map(|r| (r, colour))
        })
        .collect();
    chart
        .draw_series(
            rects
                .iter()
                .map(|(r, c)| Rectangle::new([(r.y.lo, r.z.lo), (r.y.hi, r.z.hi)], c.filled())),
        )
        .map_err(Error::draw)?;
    Ok(())
}

/// Draws a terrain outline within the view.
pub(crate) fn draw_outline(
    chart: &mut Chart<'_, '_>,
    terrain: &Terrain,
    view: &View,
    style: ShapeStyle,
) -> Result<()> {
    let points = outline(terrain, view.z.lo - 1.0);
    let floors = beyond_map(terrain, view.y)
        .into_iter()
        .map(|p| vec![(p.start, p.height), (p.end, p.height)]);
    for line in std::iter::once(points).chain(floors) {
        for piece in view.clip_polyline(&line) {
            chart
                .draw_series(std::iter::once(PathElement::new(piece, style)))
                .map_err(Error::draw)?;
        }
    }
    Ok(())
}

/// The virtual surface over the ground pieces of `terrain` raised by `offset` (nothing over
/// holes): one polyline per run of adjacent ground pieces, with the steps between them.
pub(crate) fn ground_lines(terrain: &Terrain, offset: Real) -> Vec<Vec<(Real, Real)>> {
    let mut lines = Vec::new();
    let mut current: Vec<(Real, Real)> = Vec::new();
    for p in terrain.pieces() {
        if p.surface != Surface::Ground {
            if current.len() >= 2 {
                lines.push(std::mem::take(&mut current));
            }
            current.clear();
            continue;
        }
        let h = p.height + offset;
        current.push((p.start, h));
        current.push((p.end, h));
    }
    if current.len() >= 2 {
        lines.push(current);
    }
    lines
}

/// Draws the mesh and the axes (`y (m)`, `z (m)`) of a terrain chart.
pub(crate) fn draw_axes(chart: &mut Chart<'_, '_>, y_labels: usize) -> Result<()> {
    chart
        .configure_mesh()
        .x_desc("y (m)")
        .y_desc("z (m)")
        .x_labels(16)
        .y_labels(y_labels)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .bold_line_style(BLACK.mix(0.07))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(Error::draw)
}

/// Draws polylines solid within the view.
pub(crate) fn draw_lines(
    chart: &mut Chart<'_, '_>,
    lines: &[Vec<(Real, Real)>],
    view: &View,
    style: ShapeStyle,
) -> Result<()> {
    for line in lines {
        for piece in view.clip_polyline(line) {
            chart
                .draw_series(std::iter::once(PathElement::new(piece, style)))
                .map_err(Error::draw)?;
        }
    }
    Ok(())
}

/// Draws raster rectangles (clipped to the view) filled with `colour` at `alpha`.
pub(crate) fn draw_rects(
    chart: &mut Chart<'_, '_>,
    rects: &[Rect],
    view: &View,
    colour: RGBColor,
    alpha: f64,
) -> Result<()> {
    let style = colour.mix(alpha).filled();
    chart
        .draw_series(
            rects
                .iter()
                .filter_map(|r| view.clip_rect(r))
                .map(|r| Rectangle::new([(r.y.lo, r.z.lo), (r.y.hi, r.z.hi)], style)),
        )
        .map_err(Error::draw)?;
    Ok(())
}

/// How an entry of the side legend is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Glyph {
    /// A filled square.
    Fill(RGBColor, f64),
    /// A line.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A circle marker.
    Circle(RGBColor),
    /// A triangle marker.
    Triangle(RGBColor),
    /// A cross marker.
    Cross(RGBColor),
    /// A ring (an unfilled circle).
    Ring(RGBColor),
}

/// Draws the legend entries top-down in `area` (pixel coordinates), in a framed box.
pub(crate) fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    top: i32,
    entries: &[(String, Glyph)],
) -> Result<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, _) = area.dim_in_pixel();
    let line_h = 22;
    let x0 = 8;
    let box_w = w as i32 - 16;
    let box_h = entries.len() as i32 * line_h + 12;
    area.draw(&Rectangle::new(
        [(x0, top), (x0 + box_w, top + box_h)],
        ShapeStyle::from(&WHITE).filled(),
    ))
    .map_err(Error::draw)?;
    area.draw(&Rectangle::new(
        [(x0, top), (x0 + box_w, top + box_h)],
        ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(1),
    ))
    .map_err(Error::draw)?;
    let font = (FONT, 15).into_font().color(&BLACK);
    for (i, (label, glyph)) in entries.iter().enumerate() {
        let cy = top + 6 + i as i32 * line_h + line_h / 2;
        let gx = x0 + 10;
        match *glyph {
            Glyph::Fill(c, a) => area.draw(&Rectangle::new(
                [(gx, cy - 7), (gx + 24, cy + 7)],
                c.mix(a).filled(),
            )),
            Glyph::Line(c, width) => area.draw(&PathElement::new(
                vec![(gx, cy), (gx + 24, cy)],
                c.stroke_width(width),
            )),
            Glyph::Dashed(c, width) => area.draw(&DashedPathElement::new(
                vec![(gx, cy), (gx + 24, cy)],
                5,
                3,
                c.stroke_width(width),
            )),
            Glyph::Circle(c) => area.draw(&Circle::new((gx + 12, cy), 5, c.filled())),
            Glyph::Triangle(c) => area.draw(&TriangleMarker::new((gx + 12, cy), 7, c.filled())),
            Glyph::Cross(c) => area.draw(&Cross::new((gx + 12, cy), 6, c.stroke_width(3))),
            Glyph::Ring(c) => area.draw(&Circle::new((gx + 12, cy), 6, c.stroke_width(2))),
        }
        .map_err(Error::draw)?;
        area.draw(&Text::new(
            label.clone(),
            (gx + 34, cy),
            font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(Error::draw)?;
    }
    Ok(())
}

/// Tick label with as few decimals as the tick step needs.
pub(crate) fn tick(v: &f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if (r - r.round()).abs() < 1e-9 {
        format!("{r:.0}")
    } else if ((r * 10.0) - (r * 10.0).round()).abs() < 1e-9 {
        format!("{r:.1}")
    } else {
        format!("{r:.2}")
    }
}

/// The parts of `other`'s outline where it differs from `base`: horizontal stretches at `other`'s
/// height where the two heights differ, and the vertical steps of `other` next to them.
pub(crate) fn differing_outline(base: &Terrain, other: &Terrain) -> Vec<Vec<(Real, Real)>> {
    let (b0, b1) = base.extent();
    let (o0, o1) = other.extent();
    let mut cuts: Vec<Real> = other
        .pieces()
        .iter()
        .chain(base.pieces())
        .flat_map(|p| [p.start, p.end])
        .filter(|y| y.is_finite() && *y >= o0 && *y <= o1)
        .collect();
    cuts.sort_by(Real::total_cmp);
    cuts.dedup();
    // Elementary stretches of `other`'s map with their heights and whether they differ.
    let stretches: Vec<(Real, Real, Real, bool)> = cuts
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let h = piece_height(other, mid);
            let off_base = mid < b0 || mid > b1;
            let differs = off_base || (piece_height(base, mid) - h).abs() > 1e-9;
            (w[0], w[1], h, differs)
        })
        .collect();
    let mut lines: Vec<Vec<(Real, Real)>> = Vec::new();
    let mut current: Vec<(Real, Real)> = Vec::new();
    for (i, &(a, b, h, differs)) in stretches.iter().enumerate() {
        if !differs {
            if current.len() >= 2 {
                lines.push(std::mem::take(&mut current));
            }
            current.clear();
            continue;
        }
        if current.is_empty() {
            // The step up or down from the previous stretch (or from below at the map's end).
            let before = if i == 0 {
                None
            } else {
                Some(stretches[i - 1].2)
            };
            if let Some(hb) = before {
                current.push((a, hb));
            }
        }
        current.push((a, h));
        current.push((b, h));
        let after = stretches.get(i + 1);
        match after {
            Some(&(_, _, ha, d)) if !d => current.push((b, ha)),
            _ => {}
        }
    }
    if current.len() >= 2 {
        lines.push(current);
    }
    lines
}

/// Height of the piece holding `y` (the right one at a boundary).
fn piece_height(t: &Terrain, y: Real) -> Real {
    t.piece_index_at(y)
        .and_then(|i| t.pieces().get(i))
        .map_or(t.off_map_height(), |p| p.height)
}

/// Draws polylines dashed within the view.
pub(crate) fn draw_dashed(
    chart: &mut Chart<'_, '_>,
    lines: &[Vec<(Real, Real)>],
    view: &View,
    style: ShapeStyle,
) -> Result<()> {
    for line in lines {
        for piece in view.clip_polyline(line) {
            chart
                .draw_series(std::iter::once(DashedPathElement::new(piece, 7, 5, style)))
                .map_err(Error::draw)?;
        }
    }
    Ok(())
}

/// The bottom of a view over terrains: 0.3 m under the lowest ground, lower still to show the
/// floors of holes down to 1.3 m under the lowest ground.
pub(crate) fn view_bottom(terrains: &[&Terrain]) -> Real {
    let ground = terrains
        .iter()
        .map(|t| ground_range(t).0)
        .fold(Real::INFINITY, Real::min);
    let floors = terrains
        .iter()
        .flat_map(|t| t.pieces().iter())
        .filter(|p| p.surface == Surface::Hole)
        .map(|p| p.height - 0.15)
        .fold(Real::INFINITY, Real::min);
    (ground - 0.3).min(floors.max(ground - 1.3))
}

/// The virtual surfaces of two terrains differ (piece by piece).
pub(crate) fn differs(a: &Terrain, b: &Terrain) -> bool {
    // Pieces cut into sections are not different ground (a map kept on its section lattice).
    a.joined().pieces() != b.joined().pieces()
}

/// Lowest and highest ground height of a terrain (holes excluded; the hole floors when there
/// is no ground, which validated terrains never have).
pub(crate) fn ground_range(t: &Terrain) -> (Real, Real) {
    let (lo, hi) = t
        .pieces()
        .iter()
        .filter(|p| p.surface == Surface::Ground)
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.height), hi.max(p.height))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        t.height_range()
    }
}

#[cfg(test)]
mod tests {
    use super::caption_size;

    #[test]
    fn long_titles_get_a_smaller_font_that_fits() {
        let width = 1300;
        assert_eq!(caption_size("fig9: a short title", width, 24), 24);
        assert_eq!(caption_size("fig9: a short title", width, 22), 22);
        for chars in [100, 150, 200] {
            let title = "x".repeat(chars);
            let size = caption_size(&title, width, 24);
            assert!(size < 24, "{chars} chars: {size}");
            assert!(
                0.55 * size as f64 * chars as f64 <= width as f64,
                "{chars} chars overflow"
            );
        }
        assert_eq!(caption_size(&"x".repeat(10_000), width, 24), 11);
    }
}
