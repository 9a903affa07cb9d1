//! Paper Fig. 10: mean ε_d against the true perimeter length, one line per number of UAVs.

use super::{
    centred_note, count_colour, finite_max, font, legend_line, render_png, sorted_unique, tick_formatter, title, GRID_C,
};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// One line of Fig. 10: mean ε_d against true perimeter length, for one historical scenario
/// and one UAV count.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig10Series {
    /// Historical scenario name.
    pub historical: String,
    /// Number of UAVs.
    pub uavs: usize,
    /// (true perimeter length m, mean ε_d m), sorted by length.
    pub points: Vec<(f64, f64)>,
}

/// Paper Fig. 10: one panel per historical scenario: mean ε_d of SWS (as in the paper; the
/// title says SWS) against the true perimeter length (km), one line per number of UAVs (light
/// to dark as the team grows).
pub fn fig10_png(path: &Path, series: &[Fig10Series]) -> Result<()> {
    fig10_png_titled(path, series, "SWS: mean perimeter error ε_d against true perimeter length")
}

/// [`fig10_png`] with a caller's title (e.g. for an estimator other than SWS).
pub fn fig10_png_titled(path: &Path, series: &[Fig10Series], title_text: &str) -> Result<()> {
    let hists = sorted_unique(series.iter().map(|s| s.historical.as_str()));
    let n = hists.len().max(1);
    let size = (n as u32 * 520 + 20, 520);
    let max_uavs = series.iter().map(|s| s.uavs).max().unwrap_or(1);
    let mut counts: Vec<usize> = series.iter().map(|s| s.uavs).collect();
    counts.sort();
    counts.dedup();
    render_png(path, size, |root| {
        let (header, body) = root.split_vertically(86);
        title(&header, title_text, 8)?;
        let mut x = 20;
        for &m in &counts {
            let label = if m == 1 { "1 UAV".to_string() } else { format!("{m} UAVs") };
            x = legend_line(&header, x, 60, count_colour(m, max_uavs).stroke_width(3), false, &label)?;
        }
        if hists.is_empty() {
            return centred_note(&body, "no data");
        }
        let body = body.margin(0, 10, 10, 10);
        for (h, panel) in hists.iter().zip(body.split_evenly((1, n))) {
            let of_h: Vec<&Fig10Series> = series.iter().filter(|s| &s.historical == h).collect();
            let pts = || of_h.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
            let x_max = finite_max(pts().map(|p| p.0 / 1000.0)).unwrap_or(1.0).max(1e-6);
            let x_min = pts().map(|p| p.0 / 1000.0).reduce(f64::min).unwrap_or(0.0).min(x_max * 0.999);
            let y_max = finite_max(pts().map(|p| p.1)).unwrap_or(1.0).max(1e-6);
            let panel = panel.titled(&format!("historical {h}"), font(18))?;
            let mut chart = ChartBuilder::on(&panel)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x_min..x_max * 1.02, 0.0..y_max * 1.1)?;
            let fx = tick_formatter(x_max - x_min);
            chart
                .configure_mesh()
                .x_labels(6)
                .x_label_formatter(&fx)
                .y_label_formatter(&|v| format!("{v:.0}"))
                .label_style(font(14))
                .x_desc("true perimeter length (km)")
                .y_desc("ε_d (m)")
                .axis_desc_style(font(15))
                .light_line_style(WHITE)
                .bold_line_style(GRID_C)
                .draw()?;
            let mut sorted = of_h.clone();
            sorted.sort_by_key(|s| s.uavs);
            for s in sorted {
                let c = count_colour(s.uavs, max_uavs);
                let mut line: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .map(|p| (p.0 / 1000.0, p.1))
                    .collect();
                line.sort_by(|a, b| a.0.total_cmp(&b.0));
                // Markers show where the length bins are.
                chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
                chart.draw_series(LineSeries::new(line, c.stroke_width(2)))?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig10_survives_empty_and_odd_inputs() {
        let dir = tempfile::tempdir().unwrap();
        fig10_png(&dir.path().join("d.png"), &[]).unwrap();
        let one10 = vec![Fig10Series { historical: "B".into(), uavs: 2, points: vec![(1000.0, 5.0)] }];
        fig10_png(&dir.path().join("f.png"), &one10).unwrap();
    }
}
