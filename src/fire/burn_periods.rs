//! FARSITE's burn periods: the windows of each day in which a fire spreads (a multi-day run
//! that burns in the afternoons); outside them the front holds where it is.

use crate::fire::fronts::SpreadModel;
use crate::fire::terrain::GroundEllipse;
use crate::math::Point;

/// Windows `[start, end)` in minutes since the run's start, sorted, not overlapping.
#[derive(Debug, Clone, PartialEq)]
pub struct BurnPeriods {
    windows: Vec<(f64, f64)>,
}

impl BurnPeriods {
    /// From windows in any order (empty or reversed ones dropped, overlapping ones joined).
    pub fn new(mut windows: Vec<(f64, f64)>) -> Self {
        windows.retain(|&(a, b)| a.is_finite() && b.is_finite() && b > a);
        windows.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut joined: Vec<(f64, f64)> = Vec::with_capacity(windows.len());
        for (a, b) in windows {
            match joined.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => joined.push((a, b)),
            }
        }
        Self { windows: joined }
    }

    /// The windows, sorted.
    pub fn windows(&self) -> &[(f64, f64)] {
        &self.windows
    }

    /// Whether the fire spreads at `t_min`.
    pub fn burning(&self, t_min: f64) -> bool {
        let k = self.windows.partition_point(|w| w.1 <= t_min);
        self.windows.get(k).is_some_and(|w| w.0 <= t_min)
    }

    /// The first window edge after `t_min` (a step must end there).
    pub fn next_edge_after(&self, t_min: f64) -> Option<f64> {
        self.windows.iter().flat_map(|w| [w.0, w.1]).find(|&e| e > t_min)
    }
}

/// A spread model that spreads only within burn periods.
pub struct WithinBurnPeriods<'a, M> {
    pub model: &'a mut M,
    pub periods: &'a BurnPeriods,
}

impl<M: SpreadModel> SpreadModel for WithinBurnPeriods<'_, M> {
    fn ellipse_at(&mut self, x_m: f64, y_m: f64, t_min: f64) -> GroundEllipse {
        if self.periods.burning(t_min) {
            self.model.ellipse_at(x_m, y_m, t_min)
        } else {
            crate::fire::landscape_model::STILL
        }
    }

    fn limit_move(&self, from: Point, to: Point) -> Point {
        self.model.limit_move(from, to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fire::ellipse::EllipseParams;
    use crate::fire::fronts::{Fronts, FrontsParams, Islands};
    use crate::fire::simulate::{simulate_fronts, FrontsSchedule};
    use crate::geometry::aabb::Aabb;
    use crate::geometry::ring::regular_polygon;
    use crate::geometry::RediscretiseParams;
    use crate::math::pt;

    struct Uniform;
    impl SpreadModel for Uniform {
        fn ellipse_at(&mut self, _x: f64, _y: f64, _t: f64) -> GroundEllipse {
            GroundEllipse::flat(EllipseParams::new(10.0, 4.0, 8.0), 0.0)
        }
    }

    #[test]
    fn windows_are_sorted_joined_and_asked() {
        let p = BurnPeriods::new(vec![(1440.0, 1920.0), (0.0, 480.0), (400.0, 500.0), (900.0, 800.0)]);
        assert_eq!(p.windows(), &[(0.0, 500.0), (1440.0, 1920.0)]);
        assert!(p.burning(0.0) && p.burning(499.9) && !p.burning(500.0) && !p.burning(1000.0) && p.burning(1440.0));
        assert_eq!(p.next_edge_after(0.0), Some(500.0));
        assert_eq!(p.next_edge_after(500.0), Some(1440.0));
        assert_eq!(p.next_edge_after(1920.0), None);
    }

    /// On uniform ground a fire that burns two 60-min windows ends where a 120-min run does,
    /// and holds between them.
    #[test]
    fn the_front_holds_outside_the_windows() {
        let params = FrontsParams {
            rediscretise: RediscretiseParams { omega_m: 30.0, merge_fraction: 0.1 },
            bounds: Aabb::new(pt(-1e5, -1e5), pt(1e5, 1e5)),
            max_spacing_m: 60.0,
            islands: Islands::Keep { min_area_m2: 1.0 },
        };
        let ign = regular_polygon(pt(0.0, 0.0), 2.0, 16);
        let sched = |minutes| FrontsSchedule {
            minutes,
            snapshot_every_min: 60.0,
            dt_max_s: 600.0,
            distance_resolution_m: 30.0,
            max_vertices: f64::INFINITY,
        };
        let periods = BurnPeriods::new(vec![(0.0, 60.0), (180.0, 240.0)]);
        let mut u = Uniform;
        let mut model = WithinBurnPeriods { model: &mut u, periods: &periods };
        let run = simulate_fronts(
            Fronts::from_rings(std::slice::from_ref(&ign), 0.0),
            &mut model,
            &params,
            &sched(300.0),
            |t| periods.next_edge_after(t),
            |_| {},
        );
        let area_at = |t: f64| run.snapshots.iter().find(|s| (s.t_min - t).abs() < 1e-9).map(|s| s.area_m2()).unwrap();
        assert!(area_at(60.0) > 1000.0);
        assert_eq!(area_at(60.0), area_at(120.0), "holds after the first window");
        assert_eq!(area_at(60.0), area_at(180.0));
        assert_eq!(area_at(240.0), area_at(300.0), "holds after the second");
        let mut straight = Uniform;
        let whole = simulate_fronts(
            Fronts::from_rings(std::slice::from_ref(&ign), 0.0),
            &mut straight,
            &params,
            &sched(120.0),
            |_| None,
            |_| {},
        );
        let rel = (area_at(300.0) - whole.fronts.area_m2()).abs() / whole.fronts.area_m2();
        assert!(
            rel < 0.01,
            "two 60-min windows {} m² against 120 min straight {} m²",
            area_at(300.0),
            whole.fronts.area_m2()
        );
    }
}
