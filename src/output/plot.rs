//! PNG figures with plotters' bitmap backend: the paper's Fig. 8 (snapshots of the true and
//! estimated perimeters with the UAVs), Fig. 9 (E_d against the number of UAVs) and Fig. 10
//! (ε_d against the true perimeter length).
//!
//! Text is drawn with DejaVu Sans, embedded in the binary (assets/DejaVuSans.ttf, licence in
//! assets/DejaVu-LICENSE) and registered with plotters' ab_glyph backend, so figures look the
//! same on every machine and no system font lookup is needed.
//!
//! Every figure is rendered to a temporary file in the target directory and renamed into
//! place, so a killed run never leaves a half-written PNG. Empty inputs draw an empty figure
//! with a note rather than failing.

use crate::error::{Error, Result};
use crate::geometry::Aabb;
use crate::math::{pt, Point};
use crate::mission::{Frame, UavView};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// The family every figure asks for; the embedded font is registered under it.
const FONT: &str = "sans-serif";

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

// Colours: the estimators keep the same colour in every figure; UAVs get colours not used by
// any perimeter (tab10 palette, which stays distinguishable for common colour blindness).
const TRUTH_C: RGBColor = RGBColor(0, 0, 0);
const SWS_C: RGBColor = RGBColor(31, 119, 180);
const SWH_C: RGBColor = RGBColor(255, 127, 14);
const MWU_C: RGBColor = RGBColor(44, 160, 44);
const UAV_C: [RGBColor; 6] = [
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
];
/// Fig. 10: one colour per UAV count, light to dark (viridis samples).
const COUNT_C: [RGBColor; 6] = [
    RGBColor(253, 231, 37),
    RGBColor(122, 209, 81),
    RGBColor(34, 168, 132),
    RGBColor(42, 120, 142),
    RGBColor(65, 68, 135),
    RGBColor(68, 1, 84),
];
const GRID_C: RGBColor = RGBColor(225, 225, 225);

fn estimator_colour(name: &str) -> RGBColor {
    match name.to_ascii_uppercase().as_str() {
        "SWS" => SWS_C,
        "SWH" => SWH_C,
        "MWU" => MWU_C,
        _ => RGBColor(127, 127, 127),
    }
}

fn uav_colour(k: usize) -> RGBColor {
    UAV_C[k % UAV_C.len()]
}

fn count_colour(uavs: usize, max_uavs: usize) -> RGBColor {
    // Spread the counts over the palette, skipping its palest end so every line shows on white.
    let n = max_uavs.max(1);
    let span = COUNT_C.len() - 2;
    let i = 1 + (uavs.saturating_sub(1).min(n - 1) * span) / (n - 1).max(1);
    COUNT_C[i.min(COUNT_C.len() - 1)]
}

/// Register the embedded font once; plotters keeps it in a global table.
fn ensure_font() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(Error::Runtime("the embedded DejaVu Sans font could not be loaded".into()))
    }
}

fn font(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().into()
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Render `size` pixels with `draw` into `path` (PNG), atomically: a temp file with a .png
/// extension (the encoder picks the format from it) in the same directory, then a rename.
fn render_png(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area) -> DrawResult<()>) -> Result<()> {
    ensure_font()?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "figure".into());
    let tmp = dir.join(format!(".{name}.tmp{}.png", std::process::id()));
    let werr = |e: &dyn std::fmt::Display| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    };
    let result = (|| -> DrawResult<()> {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(werr(&e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::Write { path: path.to_path_buf(), source: e }
    })
}

/// A view rectangle in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
struct View {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl View {
    fn empty() -> Self {
        View { x0: f64::INFINITY, x1: f64::NEG_INFINITY, y0: f64::INFINITY, y1: f64::NEG_INFINITY }
    }

    fn add(&mut self, x: f64, y: f64) {
        if x.is_finite() && y.is_finite() {
            self.x0 = self.x0.min(x);
            self.x1 = self.x1.max(x);
            self.y0 = self.y0.min(y);
            self.y1 = self.y1.max(y);
        }
    }

    fn is_empty(&self) -> bool {
        self.x0 > self.x1
    }

    /// Pad by `frac` of the larger side (at least `min_span_m` wide in all), then widen the
    /// shorter side so that metres per pixel are the same on both axes of a `w`×`h` plot.
    fn equal_scale(&self, frac: f64, min_span_m: f64, w: u32, h: u32) -> View {
        let (cx, cy) = ((self.x0 + self.x1) * 0.5, (self.y0 + self.y1) * 0.5);
        let span = ((self.x1 - self.x0).max(self.y1 - self.y0) * (1.0 + 2.0 * frac)).max(min_span_m);
        let (sx, sy) = ((self.x1 - self.x0) * (1.0 + 2.0 * frac), (self.y1 - self.y0) * (1.0 + 2.0 * frac));
        let (w, h) = (w.max(1) as f64, h.max(1) as f64);
        // Metres per pixel: enough to fit both spans (and the minimum span on the larger axis).
        let mpp = (sx / w).max(sy / h).max(span / w.max(h));
        View { x0: cx - 0.5 * mpp * w, x1: cx + 0.5 * mpp * w, y0: cy - 0.5 * mpp * h, y1: cy + 0.5 * mpp * h }
    }

    /// Clip segment p→q to the view ([`Aabb::clip_segment`]); `None` when it lies outside.
    fn clip_segment(&self, p: (f64, f64), q: (f64, f64)) -> Option<((f64, f64), (f64, f64))> {
        let view = Aabb::new(pt(self.x0, self.y0), pt(self.x1, self.y1));
        let (t0, t1) = view.clip_segment(pt(p.0, p.1), pt(q.0, q.1))?;
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        // Unclipped ends are returned exactly, so consecutive segments still join up.
        let a = if t0 == 0.0 { p } else { (p.0 + t0 * dx, p.1 + t0 * dy) };
        let b = if t1 == 1.0 { q } else { (p.0 + t1 * dx, p.1 + t1 * dy) };
        Some((a, b))
    }

    /// Clip a polyline (closed when `closed`) to the view: the visible runs, each a polyline.
    /// plotters clamps out-of-area vertices onto the border instead of clipping, which would
    /// smear lines along the panel edge.
    fn clip_path(&self, pts: &[(f64, f64)], closed: bool) -> Vec<Vec<(f64, f64)>> {
        let n = pts.len();
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut cur: Vec<(f64, f64)> = Vec::new();
        let segs = if closed && n > 2 { n } else { n.saturating_sub(1) };
        for i in 0..segs {
            let (p, q) = (pts[i], pts[(i + 1) % n]);
            if !(p.0.is_finite() && p.1.is_finite() && q.0.is_finite() && q.1.is_finite()) {
                if cur.len() > 1 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
                continue;
            }
            match self.clip_segment(p, q) {
                Some((a, b)) => {
                    if cur.last() != Some(&a) {
                        if cur.len() > 1 {
                            runs.push(std::mem::take(&mut cur));
                        }
                        cur.clear();
                        cur.push(a);
                    }
                    cur.push(b);
                }
                None => {
                    if cur.len() > 1 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                }
            }
        }
        if cur.len() > 1 {
            runs.push(cur);
        }
        // plotters joins thick polylines with unlimited mitres: where a path turns back on itself
        // (a UAV reversing, a spike of a front) the join shoots far out of the panel. Break the
        // path there so each piece has only gentle joins.
        runs.into_iter().flat_map(split_at_sharp_turns).collect()
    }
}

fn km(p: &Point) -> (f64, f64) {
    (p.x / 1000.0, p.y / 1000.0)
}

/// Split a polyline where it turns by more than ~100°.
fn split_at_sharp_turns(run: Vec<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    const COS_MAX_TURN: f64 = -0.17; // cos 100°
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::with_capacity(run.len());
    for p in run {
        if cur.last() == Some(&p) {
            continue;
        }
        if cur.len() >= 2 {
            let (a, b) = (cur[cur.len() - 2], cur[cur.len() - 1]);
            let (u, v) = ((b.0 - a.0, b.1 - a.1), (p.0 - b.0, p.1 - b.1));
            let dot = u.0 * v.0 + u.1 * v.1;
            let norms = (u.0.hypot(u.1)) * (v.0.hypot(v.1));
            if dot < COS_MAX_TURN * norms {
                out.push(std::mem::replace(&mut cur, vec![b]));
            }
        }
        cur.push(p);
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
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

/// Tick label with as many decimals as the span needs (0.25 km ticks need two).
fn tick_formatter(span: f64) -> impl Fn(&f64) -> String {
    let decimals = if span < 0.5 {
        2
    } else if span < 5.0 {
        1
    } else {
        0
    };
    move |v: &f64| format!("{v:.decimals$}")
}

/// Draw one line sample plus its name at pixel (x, y) of `area`; returns the x after it.
fn legend_line(area: &Area, x: i32, y: i32, style: ShapeStyle, dashed: bool, label: &str) -> DrawResult<i32> {
    if dashed {
        for k in 0..3 {
            area.draw(&PathElement::new(vec![(x + k * 11, y), (x + k * 11 + 7, y)], style))?;
        }
    } else {
        area.draw(&PathElement::new(vec![(x, y), (x + 30, y)], style))?;
    }
    let tx = x + 38;
    area.draw(&Text::new(label.to_string(), (tx, y), font(16).pos(Pos::new(HPos::Left, VPos::Center))))?;
    let (w, _) = area.estimate_text_size(label, &font(16))?;
    Ok(tx + w as i32 + 26)
}

/// A note in the middle of an area (for empty inputs).
fn centred_note(area: &Area, text: &str) -> DrawResult<()> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        text.to_string(),
        (w as i32 / 2, h as i32 / 2),
        font(18).color(&RGBColor(110, 110, 110)).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}

fn title(area: &Area, text: &str, y: i32) -> DrawResult<()> {
    let (w, _) = area.dim_in_pixel();
    area.draw(&Text::new(text.to_string(), (w as i32 / 2, y), font(24).pos(Pos::new(HPos::Center, VPos::Top))))?;
    Ok(())
}

const PANEL_PX: u32 = 430;
const HEADER_PX: u32 = 96;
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

/// Paper Fig. 8: one panel per frame (the caller passes a frame every 10 min), each zoomed on
/// the fire and the UAVs at that time with equal x/y scale, axes in km. The true perimeter is
/// black, SWS blue, SWH orange dashed, MWU green; each UAV has a colour, its FOV square is
/// shaded, its track so far is a thin line, its position a triangle. One legend on top.
pub fn fig8_snapshots_png(path: &Path, frames: &[Frame], title_text: &str) -> Result<()> {
    let cols = grid_columns(frames.len());
    let rows = frames.len().div_ceil(cols).max(1);
    // At least as wide as the legend's perimeter entries; fewer columns get wider panels.
    let size = ((cols as u32 * PANEL_PX + 20).max(FIG8_MIN_WIDTH_PX), HEADER_PX + rows as u32 * PANEL_PX + 10);
    let max_uavs = frames.iter().map(|f| f.uavs.len()).max().unwrap_or(0);
    render_png(path, size, |root| {
        let (header, body) = root.split_vertically(HEADER_PX);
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
    for ring in [&f.truth, &f.sws, &f.swh, &f.mwu] {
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
    let closed = |ring: &[Point]| view.clip_path(&to_km(ring), true);
    for run in closed(&f.truth) {
        chart.draw_series(LineSeries::new(run, TRUTH_C.stroke_width(3)))?;
    }
    for run in closed(&f.mwu) {
        chart.draw_series(LineSeries::new(run, MWU_C.stroke_width(2)))?;
    }
    for run in closed(&f.swh) {
        chart.draw_series(DashedLineSeries::new(run, 9, 6, SWH_C.stroke_width(2)))?;
    }
    for run in closed(&f.sws) {
        chart.draw_series(LineSeries::new(run, SWS_C.stroke_width(2)))?;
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

/// Unique values in first-seen order, then sorted (historical names "A" < "B" < "C").
fn sorted_unique<'a>(it: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut v: Vec<String> = it.map(str::to_string).collect();
    v.sort();
    v.dedup();
    v
}

fn finite_max(it: impl Iterator<Item = f64>) -> Option<f64> {
    it.filter(|v| v.is_finite()).reduce(f64::max)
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
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert_eq!(&b[1..4], b"PNG", "not a PNG");
        let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        (be(16), be(20))
    }

    fn frames(n: usize, uavs: usize) -> Vec<Frame> {
        (0..n)
            .map(|k| {
                let t = 10.0 * (k + 1) as f64;
                let c = pt(10_000.0, 10_000.0);
                let r = 100.0 + 20.0 * t;
                Frame {
                    t_min: t,
                    truth: regular_polygon(c, r, 200),
                    sws: regular_polygon(pt(c.x + 10.0, c.y), r * 0.97, 150),
                    swh: regular_polygon(c, r * 0.7, 120),
                    mwu: regular_polygon(c, r * 0.5, 80),
                    uavs: (0..uavs)
                        .map(|j| {
                            let a = j as f64 * 2.0 + t / 30.0;
                            UavView {
                                x_m: c.x + r * a.cos(),
                                y_m: c.y + r * a.sin(),
                                z_m: 120.0,
                                fov_side_m: 240.0,
                                track: vec![pt(11_500.0, 11_500.0), pt(c.x + r * a.cos(), c.y + r * a.sin())],
                            }
                        })
                        .collect(),
                }
            })
            .collect()
    }

    #[test]
    fn view_is_equal_scale_and_contains_bounds() {
        let mut b = View::empty();
        b.add(1.0, 2.0);
        b.add(3.0, 2.5);
        let v = b.equal_scale(0.05, 0.1, 400, 300);
        assert!(v.x0 < 1.0 && v.x1 > 3.0 && v.y0 < 2.0 && v.y1 > 2.5);
        let (mx, my) = ((v.x1 - v.x0) / 400.0, (v.y1 - v.y0) / 300.0);
        assert!((mx - my).abs() < 1e-12 * mx, "{mx} vs {my}");
    }

    #[test]
    fn paths_are_broken_where_they_turn_back() {
        // a UAV going east, then straight back west: two pieces, so no mitre spike at the turn
        let runs = split_at_sharp_turns(vec![(0.0, 0.0), (1.0, 0.0), (0.0, 0.01)]);
        assert_eq!(runs, vec![vec![(0.0, 0.0), (1.0, 0.0)], vec![(1.0, 0.0), (0.0, 0.01)]]);
        // a gentle polyline (a polygon's 30° turns) stays one piece
        let ring: Vec<(f64, f64)> = (0..=12).map(|k| (f64::from(k) * std::f64::consts::FRAC_PI_6).sin_cos()).collect();
        assert_eq!(split_at_sharp_turns(ring).len(), 1);
    }

    #[test]
    fn clip_path_splits_at_the_border() {
        let v = View { x0: 0.0, x1: 1.0, y0: 0.0, y1: 1.0 };
        // In, out to the right, back in.
        let runs = v.clip_path(&[(0.5, 0.2), (2.0, 0.2), (2.0, 0.8), (0.5, 0.8)], false);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], vec![(0.5, 0.2), (1.0, 0.2)]);
        assert_eq!(runs[1], vec![(1.0, 0.8), (0.5, 0.8)]);
        // A closed square inside is one closed run of 5 points.
        let sq = [(0.1, 0.1), (0.9, 0.1), (0.9, 0.9), (0.1, 0.9)];
        assert_eq!(v.clip_path(&sq, true)[0].len(), 5);
        assert!(v.clip_path(&[(5.0, 5.0), (6.0, 6.0)], false).is_empty());
    }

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
    fn figures_survive_empty_and_odd_inputs() {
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
        fig9_png(&dir.path().join("c.png"), &[]).unwrap();
        fig10_png(&dir.path().join("d.png"), &[]).unwrap();
        let nan9 =
            vec![Fig9Series { historical: "A".into(), estimator: "SWS".into(), points: vec![(1, f64::NAN, 1.0)] }];
        fig9_png(&dir.path().join("e.png"), &nan9).unwrap();
        let one10 = vec![Fig10Series { historical: "B".into(), uavs: 2, points: vec![(1000.0, 5.0)] }];
        fig10_png(&dir.path().join("f.png"), &one10).unwrap();
    }

    #[test]
    fn unwritable_path_is_an_error_not_a_panic() {
        let e = fig9_png(Path::new("/nonexistent-dir/x/fig9.png"), &[]).unwrap_err();
        assert!(matches!(e, Error::Write { .. }), "{e}");
    }

    /// Renders the example figures to FIREFRONT_PLOT_DIR for a look (ignored: writes files).
    #[test]
    #[ignore]
    fn render_examples() {
        let dir = PathBuf::from(std::env::var("FIREFRONT_PLOT_DIR").unwrap_or_else(|_| "/tmp/ff".into()));
        std::fs::create_dir_all(&dir).unwrap();
        fig8_snapshots_png(&dir.join("fig8.png"), &frames(12, 3), "Example: 3 UAVs, historical A, seed 1").unwrap();
        let mut s9 = Vec::new();
        for h in ["A", "B", "C"] {
            for (e, base) in [("SWS", 40.0), ("SWH", 150.0), ("MWU", 90.0)] {
                let points = (1..=5).map(|m| (m, base / (1.0 + 0.3 * m as f64), 5.0 + base * 0.05)).collect();
                s9.push(Fig9Series { historical: h.into(), estimator: e.into(), points });
            }
        }
        fig9_png(&dir.join("fig9.png"), &s9).unwrap();
        let mut s10 = Vec::new();
        for h in ["A", "B", "C"] {
            for m in 1..=5 {
                let points = (1..40).map(|k| (k as f64 * 500.0, k as f64 * 2.0 / m as f64 + 3.0)).collect();
                s10.push(Fig10Series { historical: h.into(), uavs: m, points });
            }
        }
        fig10_png(&dir.join("fig10.png"), &s10).unwrap();
    }
}
