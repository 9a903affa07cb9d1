//! PNG of a burn-probability forecast: cells coloured by probability, the P10/P50/P90 contours,
//! the start perimeter and (when known) the true perimeter at the horizon.

use crate::ensemble::forecast::ForecastResult;
use crate::error::{Error, Result};
use crate::math::Point;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// Register a system sans-serif font with plotters once; false when none was found (the plot
/// is then drawn without text).
fn font_available() -> bool {
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(|| {
        const CANDIDATES: [&str; 4] = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        ];
        for c in CANDIDATES {
            if let Ok(bytes) = std::fs::read(c) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}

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

/// Draw `r` to `path` (written to a temporary name, then renamed into place).
pub fn burn_probability_png(path: &Path, r: &ForecastResult, start_ring: &[Point]) -> Result<()> {
    let (c0, c1, r0, r1) = r.window;
    let sub = r.grid.crop(c0, c1, r0, r1);
    let (w_m, h_m) = (sub.nx as f64 * sub.cell_m, sub.ny as f64 * sub.cell_m);
    let scale = 760.0 / w_m.max(h_m);
    let text = font_available();
    let (extra_w, extra_h) = if text { (200u32, 90u32) } else { (20, 20) };
    let size = ((w_m * scale) as u32 + extra_w, (h_m * scale) as u32 + extra_h);
    // the encoder picks the format from the extension, so the temporary name ends in .png
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".tmp{}-{name}", std::process::id()));
    let werr = |e: String| Error::Write { path: path.to_path_buf(), source: std::io::Error::other(e) };
    {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| werr(e.to_string()))?;
        let (plot, legend) = root.split_horizontally(size.0 - if text { 150 } else { 0 });
        let xr = sub.x0_m..sub.x0_m + w_m;
        let yr = sub.y0_m..sub.y0_m + h_m;
        let mut b = ChartBuilder::on(&plot);
        b.margin(10);
        if text {
            b.caption(
                format!("burn probability at t = {:.0} min ({} members, {})", r.end_t_min, r.members, r.backend),
                ("sans-serif", 18),
            )
            .x_label_area_size(35)
            .y_label_area_size(60);
        }
        let mut chart = b.build_cartesian_2d(xr, yr).map_err(|e| werr(e.to_string()))?;
        if text {
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x (m, east)")
                .y_desc("y (m, north)")
                .draw()
                .map_err(|e| werr(e.to_string()))?;
        }
        let cells = (r0..r1).flat_map(|row| (c0..c1).map(move |col| (row, col))).filter_map(|(row, col)| {
            let p = r.probability[row * r.grid.nx + col];
            (p > 0.0).then(|| {
                let x = r.grid.x0_m + col as f64 * r.grid.cell_m;
                let y = r.grid.y0_m + row as f64 * r.grid.cell_m;
                Rectangle::new([(x, y), (x + r.grid.cell_m, y + r.grid.cell_m)], colour(p).filled())
            })
        });
        chart.draw_series(cells).map_err(|e| werr(e.to_string()))?;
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
                    chart
                        .draw_series(LineSeries::new(closed(ring), c.stroke_width(2)))
                        .map_err(|e| werr(e.to_string()))?;
                }
            }
        }
        chart
            .draw_series(LineSeries::new(closed(start_ring), RGBColor(90, 90, 90).stroke_width(1)))
            .map_err(|e| werr(e.to_string()))?;
        if let Some(tr) = &r.truth_final {
            chart.draw_series(LineSeries::new(closed(tr), BLACK.stroke_width(2))).map_err(|e| werr(e.to_string()))?;
        }
        if text {
            let lines: [(&str, RGBColor); 5] = [
                ("P10 contour", styles[0].1),
                ("P50 contour", styles[1].1),
                ("P90 contour", styles[2].1),
                ("true perimeter", BLACK),
                ("start perimeter", RGBColor(90, 90, 90)),
            ];
            for (k, (label, c)) in lines.iter().enumerate() {
                let y = 60 + 22 * k as i32;
                legend
                    .draw(&PathElement::new(vec![(5, y), (30, y)], c.stroke_width(3)))
                    .map_err(|e| werr(e.to_string()))?;
                legend.draw(&Text::new(*label, (36, y - 7), ("sans-serif", 13))).map_err(|e| werr(e.to_string()))?;
            }
            for k in 0..=10 {
                let p = k as f32 / 10.0;
                let y = 200 + 18 * (10 - k);
                legend
                    .draw(&Rectangle::new([(5, y), (30, y + 18)], colour(p.max(0.01)).filled()))
                    .map_err(|e| werr(e.to_string()))?;
                if k % 2 == 0 {
                    legend
                        .draw(&Text::new(format!("{p:.1}"), (36, y + 2), ("sans-serif", 12)))
                        .map_err(|e| werr(e.to_string()))?;
                }
            }
        }
        root.present().map_err(|e| werr(e.to_string()))?;
    }
    std::fs::rename(&tmp, path).map_err(|source| Error::Write { path: path.to_path_buf(), source })?;
    Ok(())
}
