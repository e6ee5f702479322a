//! From how much of a domain's slice the SLIP reaches a goal: one point per (state, goal) pair,
//! the reached fraction of the slice against the state's forward speed, per setting.

use hop_dynamics::Real;
use plotters::prelude::*;

use super::common::{SETTINGS, distribution_chart, ensure_fonts, framed_legend, reference_line};
use crate::{Error, Result};

/// One scanned (state, goal) pair: the state's forward speed `|yd|` (m/s), the length of the
/// domain's slice `{y : (y, z, yd) in D}` at its height and speed, and the length of the part
/// of it from which the SLIP deadbeat reaches the goal (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliceReach {
    /// The state's forward speed `|yd|`, m/s.
    pub speed: Real,
    /// The domain's slice length in `y`, m.
    pub slice: Real,
    /// The length of the slice from which the SLIP reaches the goal, m.
    pub reached: Real,
}

impl SliceReach {
    /// `reached / slice` in percent; `None` for an empty or non-finite slice.
    pub fn percent(&self) -> Option<Real> {
        (self.slice > 0.0 && self.slice.is_finite() && self.reached.is_finite())
            .then(|| 100.0 * (self.reached / self.slice).clamp(0.0, 1.0))
    }
}

/// Draws, per setting of `series` (label, pairs), the reached percentage of each pair's slice
/// against its state's speed (pairs with an empty slice left out), with `target` (%) as a
/// horizontal line, as an SVG document.
pub fn scan_figure(title: &str, series: &[(&str, &[SliceReach])], target: Real) -> Result<String> {
    ensure_fonts()?;
    let speed_hi = series
        .iter()
        .flat_map(|(_, v)| v.iter().map(|s| s.speed))
        .filter(|v| v.is_finite())
        .fold(0.5, Real::max);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 600)).into_drawing_area();
        let mut chart = distribution_chart(
            &root,
            title,
            (0.0..speed_hi * 1.02, -2.0..102.0),
            (
                "forward speed |yd| of the state (m/s)",
                "slice of D from which the SLIP reaches the goal (%)",
            ),
        )?;
        for (i, (label, pairs)) in series.iter().enumerate() {
            let points: Vec<(Real, Real)> = pairs
                .iter()
                .filter(|s| s.speed.is_finite())
                .filter_map(|s| s.percent().map(|p| (s.speed, p)))
                .collect();
            let colour = SETTINGS[i % SETTINGS.len()];
            let full = points.iter().filter(|(_, p)| *p >= target).count();
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, colour.mix(0.6).filled())),
                )
                .map_err(Error::draw)?
                .label(format!(
                    "{label}: {full} of {} pairs reached from >= {target}% of the slice",
                    points.len()
                ))
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        }
        reference_line(
            &mut chart,
            vec![(0.0, target), (speed_hi * 1.02, target)],
            format!("target: {target}%"),
        )?;
        // Between the target line and the bulk of the points below it, right of centre.
        framed_legend(&mut chart, SeriesLabelPosition::Coordinate(380, 40))?;
        root.present().map_err(Error::draw)?;
    }
    Ok(svg)
}
