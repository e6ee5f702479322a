//! The distribution of SLIP deadbeat residuals: one cumulative curve per setting, log residual.

use hop_dynamics::Real;
use plotters::prelude::*;

use super::common::{FONT, SETTINGS, caption_size, ensure_fonts, framed_legend, reference_line};
use crate::{Error, Result};

/// Draws the empirical CDFs of `series` (label, residuals) over `log10(residual)`, with the
/// solved tolerance as a vertical line, as an SVG document.
pub fn residual_figure(title: &str, series: &[(&str, &[Real])], tolerance: Real) -> Result<String> {
    ensure_fonts()?;
    let floor = 1e-12;
    let log = |r: Real| r.max(floor).log10();
    let hi = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|r| r.is_finite())
        .fold(1.0, Real::max);
    let x_range = log(floor)..log(hi).ceil().max(1.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(Error::draw)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, caption_size(title, 1000, 22)))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(x_range, 0.0..100.0)
            .map_err(Error::draw)?;
        chart
            .configure_mesh()
            .x_desc(
                "log10 residual max |F_slip(X, u) - G| (m, m/s); 1e-12 and below at the left edge",
            )
            .y_desc("solves with at most this residual (%)")
            .label_style((FONT, 14))
            .draw()
            .map_err(Error::draw)?;
        for (i, (label, values)) in series.iter().enumerate() {
            let mut v: Vec<Real> = values.iter().copied().filter(|r| r.is_finite()).collect();
            if v.is_empty() {
                continue;
            }
            v.sort_by(Real::total_cmp);
            let n = v.len() as Real;
            let points: Vec<(Real, Real)> = v
                .iter()
                .enumerate()
                .map(|(k, &r)| (log(r), 100.0 * (k + 1) as Real / n))
                .collect();
            let colour = SETTINGS[i % SETTINGS.len()];
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(Error::draw)?
                .label(format!("{label} ({} solves)", v.len()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        let t = log(tolerance);
        reference_line(
            &mut chart,
            vec![(t, 0.0), (t, 100.0)],
            format!("solved: residual <= {tolerance:e}"),
        )?;
        framed_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        root.present().map_err(Error::draw)?;
    }
    Ok(svg)
}
