//! The distribution of SLIP deadbeat residuals: one cumulative curve per setting, log residual.

use hop_dynamics::Real;
use plotters::prelude::*;

use super::common::{SETTINGS, distribution_chart, ensure_fonts, framed_legend, reference_line};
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
        let mut chart = distribution_chart(
            &root,
            title,
            (x_range, 0.0..100.0),
            (
                "log10 residual max |F_slip(X, u) - G| (m, m/s); 1e-12 and below at the left edge",
                "solves with at most this residual (%)",
            ),
        )?;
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
