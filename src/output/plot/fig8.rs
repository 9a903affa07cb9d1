//! Paper Fig. 8: snapshots of the true and estimated perimeters with the UAVs.

use super::{
    centred_note, font, legend_line, render_png, tick_formatter, title, uav_colour, Area, DrawResult, View, GRID_C,
    MWU_C, SWE_C, SWH_C, SWS_C, TRUTH_C,
};
use crate::error::Result;
use crate::math::Point;
use crate::mission::{Frame, UavView};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

const PANEL_PX: u32 = 430;
const HEADER_PX: u32 = 96;
/// The second legend row of a run with an assimilating ensemble (SWE and its band).
const SWE_LEGEND_PX: u32 = 28;
const PANEL_MARGIN_PX: u32 = 8;
const X_LABEL_PX: u32 = 30;
const Y_LABEL_PX: u32 = 48;
/// Fig. 8 is never narrower than this, so the legend fits above one or two panels.
const FIG8_MIN_WIDTH_PX: u32 = 1320;

/// Columns of a grid of `n` panels: rows of 4 up to 16 panels (12 snapshots of Fig. 8 are
/// 4 × 3), a near-square grid beyond.
fn grid_columns(n: usize) -> usize {
    if n <= 4 {
        n.max(1)
    } else if n <= 16 {
        4
    } else {
        (n as f64).sqrt().ceil() as usize
    }
}

fn km(p: &Point) -> (f64, f64) {
    (p.x / 1000.0, p.y / 1000.0)
}

fn to_km(ring: &[Point]) -> Vec<(f64, f64)> {
    ring.iter().map(km).collect()
}

fn fov_square_km(u: &UavView) -> Option<[(f64, f64); 4]> {
    let h = 0.5 * u.fov_side_m;
    if !(h.is_finite() && h > 0.0 && u.x_m.is_finite() && u.y_m.is_finite()) {
        return None;
    }
    let (x, y) = (u.x_m / 1000.0, u.y_m / 1000.0);
    let h = h / 1000.0;
    Some([(x - h, y - h), (x + h, y - h), (x + h, y + h), (x - h, y + h)])
}

/// The members' P10–P90 band as one polygon: the outer ring (P10), a slit to the inner one (P90),
/// the inner ring the other way round, and back (filled, the slit has no width and the inner
/// ring's inside stays open). Empty when either ring is.
fn band_polygon_km(inner: &[Point], outer: &[Point]) -> Vec<(f64, f64)> {
    if inner.len() < 3 || outer.len() < 3 {
        return Vec::new();
    }
    let n = inner.len();
    let start = outer[0];
    let j = (0..n).min_by(|&a, &b| (inner[a] - start).norm().total_cmp(&(inner[b] - start).norm())).unwrap_or(0);
    let mut out: Vec<(f64, f64)> = outer.iter().chain(std::iter::once(&start)).map(km).collect();
    out.extend((0..=n).map(|k| km(&inner[(j + n - k % n) % n])));
    out
}

/// Paper Fig. 8: one panel per frame (the caller passes a frame every 10 min), each zoomed on
/// the fire and the UAVs at that time with equal x/y scale, axes in km. The true perimeter is
/// black, SWS blue, SWH orange dashed, MWU green; each UAV has a colour, its FOV square is
/// shaded, its track so far is a thin line, its position a triangle. One legend on top. A run
/// with an assimilating ensemble adds SWE (its P50, purple dotted) and its members' P10–P90
/// band (shaded purple), with a second legend row.
pub fn fig8_snapshots_png(path: &Path, frames: &[Frame], title_text: &str) -> Result<()> {
    let cols = grid_columns(frames.len());
    let rows = frames.len().div_ceil(cols).max(1);
    let has_swe = frames.iter().any(|f| !f.swe.is_empty());
    let header_px = HEADER_PX + if has_swe { SWE_LEGEND_PX } else { 0 };
    // At least as wide as the legend's perimeter entries; fewer columns get wider panels.
    let size = ((cols as u32 * PANEL_PX + 20).max(FIG8_MIN_WIDTH_PX), header_px + rows as u32 * PANEL_PX + 10);
    let max_uavs = frames.iter().map(|f| f.uavs.len()).max().unwrap_or(0);
    render_png(path, size, |root| {
        let (header, body) = root.split_vertically(header_px);
        title(&header, title_text, 6)?;
        let (hw, _) = header.dim_in_pixel();
        header.draw(&Text::new(
            "axes in km (x east, y north); each panel zoomed on the fire and the UAVs at that time",
            (hw as i32 / 2, 36),
            font(14).color(&RGBColor(90, 90, 90)).pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
        let y = 72;
        let mut x = 20;
        x = legend_line(&header, x, y, TRUTH_C.stroke_width(3), false, "true perimeter")?;
        x = legend_line(&header, x, y, SWS_C.stroke_width(3), false, "SWS (system)")?;
        x = legend_line(&header, x, y, SWH_C.stroke_width(3), true, "SWH (historical only)")?;
        x = legend_line(&header, x, y, MWU_C.stroke_width(3), false, "MWU (UAV measurements only)")?;
        let (width, _) = header.dim_in_pixel();
        for k in 0..max_uavs {
            let c = uav_colour(k);
            let label = if k == 0 { format!("UAV {} (FOV, track)", k + 1) } else { format!("UAV {}", k + 1) };
            let need = 22 + header.estimate_text_size(&label, &font(16))?.0 as i32 + 20;
            if x + need > width as i32 - 40 {
                // More UAVs than fit: the colours repeat anyway, so say how many there are.
                let more = format!("… {} UAVs in all", max_uavs);
                header.draw(&Text::new(more, (x, y), font(16).pos(Pos::new(HPos::Left, VPos::Center))))?;
                break;
            }
            header.draw(&Rectangle::new([(x, y - 8), (x + 16, y + 8)], c.mix(0.15).filled()))?;
            header.draw(&Rectangle::new([(x, y - 8), (x + 16, y + 8)], c.stroke_width(1)))?;
            header.draw(&TriangleMarker::new((x + 8, y), 10, BLACK.filled()))?;
            header.draw(&TriangleMarker::new((x + 8, y), 6, c.filled()))?;
            header.draw(&Text::new(label.clone(), (x + 22, y), font(16).pos(Pos::new(HPos::Left, VPos::Center))))?;
            x += need;
        }
        if has_swe {
            let y = 72 + SWE_LEGEND_PX as i32;
            let x = legend_line(&header, 20, y, SWE_C.stroke_width(3), true, "SWE (assimilating ensemble, P50)")?;
            header.draw(&Rectangle::new([(x, y - 8), (x + 30, y + 8)], SWE_C.mix(0.3).filled()))?;
            header.draw(&Text::new(
                "SWE P10–P90 band (its members)",
                (x + 38, y),
                font(16).pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
        if frames.is_empty() {
            return centred_note(&body, "no snapshots");
        }
        let body = body.margin(0, 10, 10, 10);
        for (frame, panel) in frames.iter().zip(body.split_evenly((rows, cols))) {
            snapshot_panel(&panel, frame)?;
        }
        Ok(())
    })
}

fn snapshot_panel(panel: &Area, f: &Frame) -> DrawResult<()> {
    let panel = panel.titled(&format!("t = {:.0} min", f.t_min), font(18))?;
    let (aw, ah) = panel.dim_in_pixel();
    let pw = aw.saturating_sub(2 * PANEL_MARGIN_PX + Y_LABEL_PX);
    let ph = ah.saturating_sub(2 * PANEL_MARGIN_PX + X_LABEL_PX);
    let mut bounds = View::empty();
    for ring in [&f.truth, &f.sws, &f.swh, &f.mwu, &f.swe, &f.swe_p10].into_iter().chain(f.more_fires.rings()) {
        for p in ring.iter() {
            bounds.add(p.x / 1000.0, p.y / 1000.0);
        }
    }
    for u in &f.uavs {
        bounds.add(u.x_m / 1000.0, u.y_m / 1000.0);
        for c in fov_square_km(u).into_iter().flatten() {
            bounds.add(c.0, c.1);
        }
    }
    if bounds.is_empty() {
        return centred_note(&panel, "nothing to draw");
    }
    let view = bounds.equal_scale(0.06, 0.2, pw, ph);
    let mut chart = ChartBuilder::on(&panel)
        .margin(PANEL_MARGIN_PX)
        .x_label_area_size(X_LABEL_PX)
        .y_label_area_size(Y_LABEL_PX)
        .build_cartesian_2d(view.x0..view.x1, view.y0..view.y1)?;
    let fx = tick_formatter(view.x1 - view.x0);
    let fy = tick_formatter(view.y1 - view.y0);
    chart
        .configure_mesh()
        .x_labels(5)
        .y_labels(5)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(font(13))
        .light_line_style(WHITE)
        .bold_line_style(GRID_C)
        .draw()?;

    let band = band_polygon_km(&f.swe_p90, &f.swe_p10);
    if !band.is_empty() {
        chart.draw_series(std::iter::once(Polygon::new(band, SWE_C.mix(0.3).filled())))?;
    }
    for (k, u) in f.uavs.iter().enumerate() {
        let c = uav_colour(k);
        if let Some(sq) = fov_square_km(u) {
            // A square clipped by the (convex) view is still one polygon: clip its corners' box.
            let (x0, x1) = (sq[0].0.max(view.x0), sq[1].0.min(view.x1));
            let (y0, y1) = (sq[0].1.max(view.y0), sq[2].1.min(view.y1));
            if x0 < x1 && y0 < y1 {
                chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], c.mix(0.12).filled())))?;
            }
            for run in view.clip_path(&sq, true) {
                chart.draw_series(LineSeries::new(run, c.mix(0.8).stroke_width(1)))?;
            }
        }
        for run in view.clip_path(&to_km(&u.track), false) {
            chart.draw_series(LineSeries::new(run, c.mix(0.75).stroke_width(2)))?;
        }
    }
    // (a loop of several fires: every fire of each role in its style)
    let closed = |ring: &[Point]| view.clip_path(&to_km(ring), true);
    let fires = |first: &'_ Vec<Point>, more: &'_ [Vec<Point>]| {
        std::iter::once(first.clone()).chain(more.iter().cloned()).flat_map(|r| closed(&r)).collect::<Vec<_>>()
    };
    let m = &f.more_fires;
    for run in fires(&f.truth, &m.truth) {
        chart.draw_series(LineSeries::new(run, TRUTH_C.stroke_width(3)))?;
    }
    for run in fires(&f.mwu, &m.mwu) {
        chart.draw_series(LineSeries::new(run, MWU_C.stroke_width(2)))?;
    }
    for run in fires(&f.swh, &m.swh) {
        chart.draw_series(DashedLineSeries::new(run, 9, 6, SWH_C.stroke_width(2)))?;
    }
    for run in fires(&f.sws, &m.sws) {
        chart.draw_series(LineSeries::new(run, SWS_C.stroke_width(2)))?;
    }
    for run in closed(&f.swe) {
        chart.draw_series(DashedLineSeries::new(run, 3, 4, SWE_C.stroke_width(2)))?;
    }
    for (k, u) in f.uavs.iter().enumerate() {
        let p = (u.x_m / 1000.0, u.y_m / 1000.0);
        if p.0 >= view.x0 && p.0 <= view.x1 && p.1 >= view.y0 && p.1 <= view.y1 {
            // A black triangle under a smaller coloured one: an outlined marker.
            chart.draw_series(std::iter::once(TriangleMarker::new(p, 10, BLACK.filled())))?;
            chart.draw_series(std::iter::once(TriangleMarker::new(p, 6, uav_colour(k).filled())))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::tests::{frames, png_size};
    use super::*;
    use crate::math::pt;

    #[test]
    fn fig8_writes_a_png_of_the_grid_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("snapshots.png");
        fig8_snapshots_png(&path, &frames(12, 3), "test run").unwrap();
        assert_eq!(png_size(&path), (4 * PANEL_PX + 20, HEADER_PX + 3 * PANEL_PX + 10));
        // Two frames: the minimum width, one row; twelve UAVs: the legend stops in time.
        fig8_snapshots_png(&path, &frames(2, 12), "two").unwrap();
        assert_eq!(png_size(&path), (FIG8_MIN_WIDTH_PX, HEADER_PX + PANEL_PX + 10));
        // No temp file left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn fig8_of_a_run_with_an_ensemble_draws_it_and_its_band() {
        use crate::geometry::regular_polygon;
        let dir = tempfile::tempdir().unwrap();
        let (plain_path, swe_path) = (dir.path().join("plain.png"), dir.path().join("swe.png"));
        let plain = frames(4, 2);
        fig8_snapshots_png(&plain_path, &plain, "plain").unwrap();
        let with_swe: Vec<Frame> = plain
            .iter()
            .map(|f| {
                let c = crate::geometry::centroid(&f.truth);
                let r = (f.truth[0] - c).norm();
                Frame {
                    swe: regular_polygon(c, 0.99 * r, 120),
                    swe_p10: regular_polygon(c, 1.1 * r, 120),
                    swe_p90: regular_polygon(c, 0.9 * r, 120),
                    ..f.clone()
                }
            })
            .collect();
        fig8_snapshots_png(&swe_path, &with_swe, "with an ensemble").unwrap();
        let (w, h) = png_size(&plain_path);
        assert_eq!(png_size(&swe_path), (w, h + SWE_LEGEND_PX), "one more legend row");
        // the band is shaded: more of the purple-tinted pixels than a run without it has
        let purple = |path: &std::path::Path| {
            let img = image::open(path).unwrap().to_rgb8();
            img.pixels().filter(|p| p[2] > p[1] + 20 && p[0] > p[1] + 10).count()
        };
        assert!(purple(&swe_path) > purple(&plain_path) + 10_000, "{} vs {}", purple(&swe_path), purple(&plain_path));
        // the slit polygon: the outer ring, closed, then the inner one the other way round, closed
        let (inner, outer) = (regular_polygon(pt(0.0, 0.0), 900.0, 8), regular_polygon(pt(0.0, 0.0), 1100.0, 10));
        let band = band_polygon_km(&inner, &outer);
        assert_eq!(band.len(), 11 + 9);
        assert_eq!(band[0], band[10]);
        assert_eq!(band[11], band[19]);
        assert!(band_polygon_km(&[], &outer).is_empty());
    }

    #[test]
    fn fig8_survives_empty_and_odd_inputs() {
        let dir = tempfile::tempdir().unwrap();
        fig8_snapshots_png(&dir.path().join("a.png"), &[], "empty").unwrap();
        let odd = vec![
            Frame { t_min: 0.0, ..Default::default() },
            Frame { t_min: 1.0, truth: vec![pt(5.0, 5.0)], ..Default::default() },
            Frame {
                t_min: 2.0,
                truth: vec![pt(f64::NAN, 1.0), pt(2.0, 2.0), pt(3.0, 1.0)],
                uavs: vec![UavView { x_m: 1.0, y_m: 1.0, z_m: 0.0, fov_side_m: 0.0, track: vec![] }],
                ..Default::default()
            },
        ];
        fig8_snapshots_png(&dir.path().join("b.png"), &odd, "odd").unwrap();
    }
}
