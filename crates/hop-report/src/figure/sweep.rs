//! The figure of a sweep: success rate against the varied quantity, with the 95 % intervals.

use hop_dynamics::Real;
use plotters::prelude::*;

use super::common::{BLUE, FONT, PALETTE_EXTRA, RED, caption_size, ensure_fonts};
use crate::{Error, Result};

/// One curve of a sweep figure.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSeries {
    /// Legend label, e.g. `reactive` or `open_loop, noise 0.02`.
    pub label: String,
    /// `reactive` (blue), `open_loop` (red), or anything else (a palette colour).
    pub controller: String,
    /// `(x, success rate, interval low, interval high)`, by increasing `x`.
    pub points: Vec<(Real, Real, Real, Real)>,
}

/// What a sweep figure shows.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFigure {
    /// Title.
    pub title: String,
    /// Name of the varied quantity (the x axis), with its unit.
    pub x_label: String,
    /// The curves.
    pub series: Vec<SweepSeries>,
}

/// Draws the success rates (lines and markers) with their intervals (vertical bars) against the
/// varied quantity, as SVG; the curves are set 1 % of the axis apart so none hides another.
pub fn sweep_figure(fig: &SweepFigure) -> Result<String> {
    ensure_fonts()?;
    let xs = fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (lo, hi) = xs.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(Error::InvalidInput(
            "a sweep figure needs points".to_string(),
        ));
    }
    let pad = if hi > lo { 0.04 * (hi - lo) } else { 0.5 };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(Error::draw)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&fig.title, (FONT, caption_size(&fig.title, 960, 22)))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(62)
            .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..1.02)
            .map_err(Error::draw)?;
        chart
            .configure_mesh()
            .x_desc(fig.x_label.as_str())
            .y_desc("success rate (95 % Wilson interval)")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .bold_line_style(BLACK.mix(0.07))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(Error::draw)?;
        let mut palette = PALETTE_EXTRA.iter().cycle();
        // The curves side by side (1 % of the axis apart), so that equal rates do not hide one
        // another's interval; the axis still reads the varied values.
        let step = 0.01 * (hi - lo + 2.0 * pad);
        let centre = 0.5 * (fig.series.len() as Real - 1.0);
        for (i, s) in fig.series.iter().enumerate() {
            let dx = (i as Real - centre) * step;
            let colour = match s.controller.as_str() {
                "reactive" => BLUE,
                "open_loop" => RED,
                _ => *palette.next().unwrap_or(&BLUE),
            };
            let style = colour.stroke_width(2);
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().map(|p| (p.0 + dx, p.1)),
                    style,
                ))
                .map_err(Error::draw)?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
            chart
                .draw_series(s.points.iter().map(|p| {
                    PathElement::new(
                        vec![(p.0 + dx, p.2), (p.0 + dx, p.3)],
                        colour.stroke_width(2),
                    )
                }))
                .map_err(Error::draw)?;
            chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|p| Circle::new((p.0 + dx, p.1), 4, colour.filled())),
                )
                .map_err(Error::draw)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .label_font((FONT, 15))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .draw()
            .map_err(Error::draw)?;
        root.present().map_err(Error::draw)?;
    }
    Ok(svg)
}
