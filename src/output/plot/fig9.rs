//! Paper Fig. 9: E_d of each estimator against the number of UAVs.

use super::{centred_note, estimator_colour, finite_max, font, legend_line, render_png, sorted_unique, title, GRID_C};
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// One line of Fig. 9: E_d of one estimator against the number of UAVs, for one historical
/// scenario.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Fig9Series {
    /// Historical scenario name ("A", "B", "C").
    pub historical: String,
    /// "SWS", "SWH" or "MWU".
    pub estimator: String,
    /// (number of UAVs, mean E_d m, 95 % confidence half-width m).
    pub points: Vec<(usize, f64, f64)>,
}

/// Paper Fig. 9: one panel per historical scenario (A, B, C): E_d of each estimator against
/// the number of UAVs, with 95 % confidence bars. The three estimators are offset a little
/// along x so their bars do not hide each other.
pub fn fig9_png(path: &Path, series: &[Fig9Series]) -> Result<()> {
    let hists = sorted_unique(series.iter().map(|s| s.historical.as_str()));
    let n = hists.len().max(1);
    let size = (n as u32 * 520 + 20, 520);
    render_png(path, size, |root| {
        let (header, body) = root.split_vertically(86);
        title(&header, "Mean perimeter error E_d against the number of UAVs (95 % CI)", 8)?;
        let mut x = 20;
        let mut estimators = sorted_unique(series.iter().map(|s| s.estimator.as_str()));
        // Paper order: SWS, SWH, MWU first, anything else after.
        estimators.sort_by_key(|e| ["SWS", "SWH", "MWU"].iter().position(|k| k == e).unwrap_or(3));
        for e in &estimators {
            x = legend_line(&header, x, 60, estimator_colour(e).stroke_width(3), false, e)?;
        }
        if hists.is_empty() {
            return centred_note(&body, "no data");
        }
        let body = body.margin(0, 10, 10, 10);
        for (h, panel) in hists.iter().zip(body.split_evenly((1, n))) {
            let of_h: Vec<&Fig9Series> = series.iter().filter(|s| &s.historical == h).collect();
            let max_uavs = of_h.iter().flat_map(|s| s.points.iter().map(|p| p.0)).max().unwrap_or(1).max(1);
            let min_uavs = of_h.iter().flat_map(|s| s.points.iter().map(|p| p.0)).min().unwrap_or(1);
            let y_max = finite_max(
                of_h.iter().flat_map(|s| s.points.iter().map(|p| p.1 + if p.2.is_finite() { p.2 } else { 0.0 })),
            )
            .unwrap_or(1.0)
            .max(1e-6);
            let panel = panel.titled(&format!("historical {h}"), font(18))?;
            let mut chart = ChartBuilder::on(&panel)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d((min_uavs as f64 - 0.5)..(max_uavs as f64 + 0.5), 0.0..y_max * 1.1)?;
            chart
                .configure_mesh()
                .x_labels(max_uavs - min_uavs + 1)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.0}"))
                .label_style(font(14))
                .x_desc("number of UAVs")
                .y_desc("E_d (m)")
                .axis_desc_style(font(15))
                .light_line_style(WHITE)
                .bold_line_style(GRID_C)
                .draw()?;
            for s in &of_h {
                let c = estimator_colour(&s.estimator);
                let off = match s.estimator.to_ascii_uppercase().as_str() {
                    "SWS" => -0.12,
                    "SWH" => 0.0,
                    "MWU" => 0.12,
                    _ => 0.06,
                };
                let mut pts: Vec<(f64, f64, f64)> =
                    s.points.iter().filter(|p| p.1.is_finite()).map(|p| (p.0 as f64 + off, p.1, p.2)).collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                chart.draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), c.stroke_width(2)))?;
                chart.draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 4, c.filled())))?;
                // Error bars drawn as paths (plotters' ErrorBar needs a feature not enabled).
                for p in pts.iter().filter(|p| p.2.is_finite() && p.2 > 0.0) {
                    let (lo, hi, cap) = ((p.1 - p.2).max(0.0), p.1 + p.2, 0.05);
                    for seg in [
                        vec![(p.0, lo), (p.0, hi)],
                        vec![(p.0 - cap, lo), (p.0 + cap, lo)],
                        vec![(p.0 - cap, hi), (p.0 + cap, hi)],
                    ] {
                        chart.draw_series(std::iter::once(PathElement::new(seg, c.stroke_width(2))))?;
                    }
                }
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig9_survives_empty_and_odd_inputs() {
        let dir = tempfile::tempdir().unwrap();
        fig9_png(&dir.path().join("c.png"), &[]).unwrap();
        let nan9 =
            vec![Fig9Series { historical: "A".into(), estimator: "SWS".into(), points: vec![(1, f64::NAN, 1.0)] }];
        fig9_png(&dir.path().join("e.png"), &nan9).unwrap();
    }
}
