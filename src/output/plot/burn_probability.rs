//! PNG of a burn-probability forecast: cells coloured by probability, the P10/P50/P90 contours,
//! the start perimeter and (when known) the true perimeter at the horizon.

use super::{render_png, FONT};
use crate::ensemble::forecast::ForecastResult;
use crate::error::Result;
use crate::math::Point;
use plotters::prelude::*;
use std::path::Path;

/// Yellow → red → dark red for p in (0, 1].
fn colour(p: f32) -> RGBColor {
    let p = p.clamp(0.0, 1.0) as f64;
    let lerp = |a: f64, b: f64, t: f64| (a + (b - a) * t).round() as u8;
    if p < 0.5 {
        let t = p / 0.5;
        RGBColor(lerp(255.0, 240.0, t), lerp(240.0, 80.0, t), lerp(160.0, 30.0, t))
    } else {
        let t = (p - 0.5) / 0.5;
        RGBColor(lerp(240.0, 120.0, t), lerp(80.0, 0.0, t), lerp(30.0, 20.0, t))
    }
}

/// Draw `r` to `path` (rendered to a temporary name, then renamed into place) with the same
/// plotters setup and embedded DejaVu Sans as the figures ([`render_png`]).
pub fn burn_probability_png(path: &Path, r: &ForecastResult, start_rings: &[&[Point]]) -> Result<()> {
    let (c0, c1, r0, r1) = r.window;
    let sub = r.grid.crop(c0, c1, r0, r1);
    let (w_m, h_m) = (sub.nx as f64 * sub.cell_m, sub.ny as f64 * sub.cell_m);
    let scale = 760.0 / w_m.max(h_m);
    let (extra_w, extra_h) = (200u32, 90u32);
    let size = ((w_m * scale) as u32 + extra_w, (h_m * scale) as u32 + extra_h);
    render_png(path, size, |root| {
        let (plot, legend) = root.split_horizontally(size.0 - 150);
        let xr = sub.x0_m..sub.x0_m + w_m;
        let yr = sub.y0_m..sub.y0_m + h_m;
        let mut chart = ChartBuilder::on(&plot)
            .margin(10)
            .caption(
                format!("burn probability at t = {:.0} min ({} members, {})", r.end_t_min, r.members, r.backend),
                (FONT, 18),
            )
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(xr, yr)?;
        chart.configure_mesh().disable_mesh().x_desc("x (m, east)").y_desc("y (m, north)").draw()?;
        let cells = (r0..r1).flat_map(|row| (c0..c1).map(move |col| (row, col))).filter_map(|(row, col)| {
            let p = r.probability[row * r.grid.nx + col];
            (p > 0.0).then(|| {
                let x = r.grid.x0_m + col as f64 * r.grid.cell_m;
                let y = r.grid.y0_m + row as f64 * r.grid.cell_m;
                Rectangle::new([(x, y), (x + r.grid.cell_m, y + r.grid.cell_m)], colour(p).filled())
            })
        });
        chart.draw_series(cells)?;
        let closed = |ring: &[Point]| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = ring.iter().map(|p| (p.x, p.y)).collect();
            if let Some(&f) = v.first() {
                v.push(f);
            }
            v
        };
        let styles = [(0.1, RGBColor(30, 30, 200)), (0.5, RGBColor(0, 140, 0)), (0.9, RGBColor(140, 0, 140))];
        for lp in &r.contours {
            let c = styles.iter().find(|s| s.0 == lp.level).map_or(BLACK, |s| s.1);
            for poly in &lp.polygons {
                for ring in std::iter::once(&poly.outer).chain(&poly.holes) {
                    chart.draw_series(LineSeries::new(closed(ring), c.stroke_width(2)))?;
                }
            }
        }
        for ring in start_rings {
            chart.draw_series(LineSeries::new(closed(ring), RGBColor(90, 90, 90).stroke_width(1)))?;
        }
        for tr in r.truth_final.iter().flatten() {
            chart.draw_series(LineSeries::new(closed(tr), BLACK.stroke_width(2)))?;
        }
        let lines: [(&str, RGBColor); 5] = [
            ("P10 contour", styles[0].1),
            ("P50 contour", styles[1].1),
            ("P90 contour", styles[2].1),
            ("true perimeter", BLACK),
            ("start perimeter", RGBColor(90, 90, 90)),
        ];
        for (k, (label, c)) in lines.iter().enumerate() {
            let y = 60 + 22 * k as i32;
            legend.draw(&PathElement::new(vec![(5, y), (30, y)], c.stroke_width(3)))?;
            legend.draw(&Text::new(*label, (36, y - 7), (FONT, 13)))?;
        }
        for k in 0..=10 {
            let p = k as f32 / 10.0;
            let y = 200 + 18 * (10 - k);
            legend.draw(&Rectangle::new([(5, y), (30, y + 18)], colour(p.max(0.01)).filled()))?;
            if k % 2 == 0 {
                legend.draw(&Text::new(format!("{p:.1}"), (36, y + 2), (FONT, 12)))?;
            }
        }
        Ok(())
    })
}
