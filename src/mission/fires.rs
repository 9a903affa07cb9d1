//! The fires the loop follows: the truth, SWS and SWH (and MWU's seen ground) as sets of
//! separate fires, each an outer ring (CCW; pockets burn, as everywhere in the loop).
//!
//! A run from one ignition has one ring throughout and every operation is the one-ring one
//! (the paper's loop, bit for bit). Fires that meet merge into one; a fire never splits: a
//! step that cuts a fire in pieces keeps its largest, as the one-fire loop does.

use crate::field::FireInputs;
use crate::fire::{Front, StepParams};
use crate::geometry::{area, contains_point, make_ccw, perimeter_length, Aabb, Polygon};
use crate::math::Point;

/// A set of separate fires at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopFires {
    /// One outer ring per fire (CCW), in the order of the ignitions they grew from.
    pub rings: Vec<Vec<Point>>,
    pub t_min: f64,
}

impl LoopFires {
    /// Fires from their ignition rings (each made CCW).
    pub fn new(rings: Vec<Vec<Point>>, t_min: f64) -> Self {
        let rings = rings
            .into_iter()
            .map(|mut r| {
                make_ccw(&mut r);
                r
            })
            .collect();
        Self { rings, t_min }
    }

    /// Burned area of all fires, m².
    pub fn area_m2(&self) -> f64 {
        self.rings.iter().map(|r| area(r)).sum()
    }

    /// Length of every fire's perimeter, m.
    pub fn perimeter_m(&self) -> f64 {
        self.rings.iter().map(|r| perimeter_length(r)).sum()
    }

    /// Vertices of all rings.
    pub fn vertex_count(&self) -> usize {
        self.rings.iter().map(Vec::len).sum()
    }

    /// Advance by one step on field inputs (the paper's model): each fire as a [`Front`], then
    /// fires that now meet merge.
    pub fn step_on_fields(&mut self, inputs: &FireInputs, p: &StepParams) {
        let t = self.t_min;
        for ring in self.rings.iter_mut() {
            let mut f = Front { ring: std::mem::take(ring), t_min: t };
            f.step(inputs, p);
            *ring = f.ring;
        }
        if self.rings.len() > 1 {
            self.rings = crate::fusion::fires::merge_touching(std::mem::take(&mut self.rings));
        }
        self.t_min += p.dt_s / 60.0;
    }
}

/// The fires after a step that turned the fires `before` into `polygons` (their union, stepped):
/// one fire each keeps the largest polygon; of several, each fire keeps the largest polygon that
/// holds one of its sampled vertices (fires that merged share one), and a fire no polygon holds
/// keeps its ring. Empty `polygons` keep `before`.
pub fn kept_after_step(before: &[Vec<Point>], polygons: Vec<Polygon>) -> Vec<Vec<Point>> {
    // (of equal areas the last, as the one-fire loop always took)
    let largest = |among: &mut dyn Iterator<Item = usize>| {
        among.max_by(|&a, &b| polygons[a].area_m2().total_cmp(&polygons[b].area_m2()))
    };
    if before.len() <= 1 {
        return match largest(&mut (0..polygons.len())) {
            Some(k) if polygons[k].outer.len() >= 3 => vec![polygons[k].outer.clone()],
            _ => before.to_vec(),
        };
    }
    const SAMPLES: usize = 16;
    let boxes: Vec<Aabb> = polygons.iter().map(|p| Aabb::around(&p.outer)).collect();
    let mut chosen: Vec<Option<usize>> = Vec::with_capacity(before.len());
    for ring in before {
        let stride = ring.len().div_ceil(SAMPLES).max(1);
        let holds = |k: &usize| {
            ring.iter().step_by(stride).any(|&q| boxes[*k].contains(q) && contains_point(&polygons[*k].outer, q))
        };
        chosen.push(largest(&mut (0..polygons.len()).filter(|k| polygons[*k].outer.len() >= 3).filter(holds)));
    }
    let mut out = Vec::with_capacity(before.len());
    let mut taken: Vec<usize> = Vec::new();
    for (ring, c) in before.iter().zip(chosen) {
        match c {
            Some(k) if taken.contains(&k) => {}
            Some(k) => {
                taken.push(k);
                out.push(polygons[k].outer.clone());
            }
            None => out.push(ring.clone()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;

    fn poly(c: Point, r: f64) -> Polygon {
        Polygon { outer: regular_polygon(c, r, 64), holes: Vec::new() }
    }

    #[test]
    fn each_fire_keeps_its_own_polygon_and_merged_fires_one() {
        let before = vec![regular_polygon(pt(0.0, 0.0), 10.0, 32), regular_polygon(pt(500.0, 0.0), 10.0, 32)];
        // grown apart: two fires, in the ignitions' order (the polygons come in another)
        let grown = vec![poly(pt(500.0, 0.0), 30.0), poly(pt(0.0, 0.0), 20.0)];
        let k = kept_after_step(&before, grown.clone());
        assert_eq!(k, vec![grown[1].outer.clone(), grown[0].outer.clone()]);
        // a sliver cut off the first fire is dropped, not a new fire
        let cut = vec![poly(pt(0.0, 0.0), 20.0), poly(pt(40.0, 0.0), 2.0), poly(pt(500.0, 0.0), 30.0)];
        assert_eq!(kept_after_step(&before, cut).len(), 2);
        // grown into one: one fire
        let one = vec![Polygon {
            outer: vec![pt(-50.0, -50.0), pt(550.0, -50.0), pt(550.0, 50.0), pt(-50.0, 50.0)],
            holes: Vec::new(),
        }];
        assert_eq!(kept_after_step(&before, one.clone()), vec![one[0].outer.clone()]);
        // one fire: the largest polygon, as the one-fire loop keeps
        let single = &before[..1];
        let pieces = vec![poly(pt(40.0, 0.0), 2.0), poly(pt(0.0, 0.0), 20.0)];
        assert_eq!(kept_after_step(single, pieces), vec![poly(pt(0.0, 0.0), 20.0).outer]);
        assert_eq!(kept_after_step(single, Vec::new()), single.to_vec());
    }

    #[test]
    fn one_fire_on_fields_steps_as_a_front() {
        use crate::field::FireInputs;
        let inputs = FireInputs::uniform(2.0, 5.0, 0.3);
        let p = StepParams::default();
        let ring = regular_polygon(pt(1000.0, 1000.0), 30.0, 40);
        let mut f = Front::new(ring.clone(), 0.0);
        let mut fires = LoopFires::new(vec![ring], 0.0);
        for _ in 0..20 {
            f.step(&inputs, &p);
            fires.step_on_fields(&inputs, &p);
        }
        assert_eq!(fires.rings, vec![f.ring.clone()]);
        assert_eq!(fires.t_min, f.t_min);
        assert_eq!(fires.area_m2(), f.area_m2());
        assert_eq!(fires.perimeter_m(), f.perimeter_m());
    }
}
