//! PNG figures with plotters' bitmap backend: the paper's Fig. 8 (snapshots of the true and
//! estimated perimeters with the UAVs, [`fig8`]), Fig. 9 (E_d against the number of UAVs,
//! [`fig9`]) and Fig. 10 (ε_d against the true perimeter length, [`fig10`]). This module holds
//! what they share: the font, the colours, the view and clipping code, legends and titles, and
//! [`render_png`], which `ensemble::render` uses for the burn-probability map too, so every
//! PNG the program writes goes through one stack.
//!
//! Text is drawn with DejaVu Sans, embedded in the binary (assets/DejaVuSans.ttf, licence in
//! assets/DejaVu-LICENSE) and registered with plotters' ab_glyph backend, so figures look the
//! same on every machine and no system font lookup is needed.
//!
//! Every figure is rendered to a temporary file in the target directory and renamed into
//! place ([`crate::output::write_atomic_via`]), so a killed run never leaves a half-written
//! PNG. Empty inputs draw an empty figure with a note rather than failing.

mod burn_probability;
mod fig10;
mod fig8;
mod fig9;

pub use burn_probability::burn_probability_png;
pub use fig10::{fig10_png, fig10_png_titled, Fig10Series};
pub use fig8::fig8_snapshots_png;
pub use fig9::{fig9_png, Fig9Series};

use crate::error::{Error, Result};
use crate::geometry::Aabb;
use crate::math::pt;
use crate::output::write_atomic_via;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

static DEJAVU_SANS: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
/// The family every figure asks for; the embedded font is registered under it.
pub(crate) const FONT: &str = "sans-serif";

// Colours: the estimators keep the same colour in every figure; UAVs get colours not used by
// any perimeter (tab10 palette, which stays distinguishable for common colour blindness).
const TRUTH_C: RGBColor = RGBColor(0, 0, 0);
const SWS_C: RGBColor = RGBColor(31, 119, 180);
const SWH_C: RGBColor = RGBColor(255, 127, 14);
const MWU_C: RGBColor = RGBColor(44, 160, 44);
/// The assimilating ensemble's P50 (SWE) and its members' P10–P90 band.
const SWE_C: RGBColor = RGBColor(148, 103, 189);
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

pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
pub(crate) type DrawResult<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Render `size` pixels with `draw` into `path` (PNG), atomically: a temp file with a .png
/// extension (the encoder picks the format from it) in the same directory, then a rename.
/// Registers the embedded font first, so `draw` may use [`FONT`] (or "sans-serif").
pub(crate) fn render_png(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area) -> DrawResult<()>) -> Result<()> {
    ensure_font()?;
    write_atomic_via(path, ".png", |tmp| {
        let result = (|| -> DrawResult<()> {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            root.fill(&WHITE)?;
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        result.map_err(|e| Error::Write { path: path.to_path_buf(), source: std::io::Error::other(e.to_string()) })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::mission::{Frame, UavView};
    use std::path::PathBuf;

    pub(super) fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert_eq!(&b[1..4], b"PNG", "not a PNG");
        let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        (be(16), be(20))
    }

    pub(super) fn frames(n: usize, uavs: usize) -> Vec<Frame> {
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
                    swe: Vec::new(),
                    swe_p10: Vec::new(),
                    swe_p90: Vec::new(),
                    swe_score: None,
                    more_fires: Default::default(),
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
