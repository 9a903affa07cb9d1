//! Perimeter tracking (paper IV-C, Algorithm 1) and the planner plug-in point.
//!
//! - [`waypoints`]: waypoints at the simulated perimeter's segment midpoints, d^m, eq. (10).
//! - [`partition`]: eq. (11), each waypoint goes to the UAV with the least λ(w, p_j) = flight
//!   distance from p_j to its nearest waypoint + distance along the waypoint chain.
//! - [`plan_all`]: start waypoint (eq. 12), end waypoint (largest d^m in the region), and the
//!   path between them by Dijkstra over the chain graph (petgraph: edges only between
//!   neighbouring waypoints, the ring closed, weight = 3-D distance).
//! - [`circulate`]: the baseline after Casbeer et al. (2006).
//! - [`steer`]: the `uncertainty` planner, circulation that skips what the ensemble is sure of.
//! - [`guidance`]: Algorithm 2, constant-speed flight toward the current waypoint.
//!
//! Edge cases the paper leaves open (our choices):
//! - no waypoints (no simulated perimeter): every UAV gets an empty plan and holds position;
//! - an empty region (two UAVs share their nearest waypoint and the farther one gets nothing, or
//!   more UAVs than waypoints): the UAV flies to the waypoint with the largest d^m overall, and
//!   the replan on its arrival gives it a region of its own;
//! - all d^m in a region equal (e.g. all 0: the model agrees with the measurements): the end
//!   waypoint is the one farthest along the chain from the start, so the UAV sweeps its region;
//!   ties in d^m are broken the same way, then by index;
//! - a UAV already at its end waypoint (w_E = w_S): the next best waypoint of its region is used;
//!   with a one-waypoint region the plan is that waypoint.

pub mod circulate;
pub mod guidance;
pub mod steer;
pub mod waypoints;

use nalgebra::Point3;
use petgraph::graph::{NodeIndex, UnGraph};
pub use waypoints::Waypoint;

/// The chain graph: waypoint i joined to i ± 1 (closed), weight = 3-D distance.
pub fn chain_graph(wps: &[Waypoint]) -> UnGraph<(), f64> {
    let n = wps.len();
    let mut g = UnGraph::<(), f64>::with_capacity(n, n);
    for _ in 0..n {
        g.add_node(());
    }
    let edges = match n {
        0 | 1 => 0,
        2 => 1,
        _ => n,
    };
    for i in 0..edges {
        let j = (i + 1) % n;
        g.add_edge(NodeIndex::new(i), NodeIndex::new(j), (wps[j].pos - wps[i].pos).norm());
    }
    g
}

/// The chain graph of several separate fires: `per_fire[i]` consecutive waypoints are fire i's
/// closed chain, and the fires are joined into one graph by their shortest links (a minimum
/// spanning tree over the fires, each link between the two fires' nearest waypoints), so a UAV
/// may fly from one fire to the next. One fire is [`chain_graph`].
pub fn chain_graph_of_fires(wps: &[Waypoint], per_fire: &[usize]) -> UnGraph<(), f64> {
    let spans: Vec<std::ops::Range<usize>> = per_fire
        .iter()
        .scan(0usize, |at, &n| {
            let r = *at..*at + n;
            *at += n;
            Some(r)
        })
        .filter(|r| !r.is_empty())
        .collect();
    if spans.len() <= 1 || spans.last().is_some_and(|r| r.end != wps.len()) {
        return chain_graph(wps);
    }
    let mut g = UnGraph::<(), f64>::with_capacity(wps.len(), wps.len() + spans.len());
    for _ in 0..wps.len() {
        g.add_node(());
    }
    for span in &spans {
        let chain = chain_graph(&wps[span.clone()]);
        for e in chain.raw_edges() {
            let (a, b) = (span.start + e.source().index(), span.start + e.target().index());
            g.add_edge(NodeIndex::new(a), NodeIndex::new(b), e.weight);
        }
    }
    // Prim over the fires: the nearest waypoint pair of two fires is their link (every pair's
    // found once)
    let k = spans.len();
    let mut links = vec![(f64::INFINITY, 0usize, 0usize); k * k];
    for a in 0..k {
        for b in a + 1..k {
            let mut best = (f64::INFINITY, spans[a].start, spans[b].start);
            for i in spans[a].clone() {
                for j in spans[b].clone() {
                    let d = (wps[j].pos - wps[i].pos).norm();
                    if d < best.0 {
                        best = (d, i, j);
                    }
                }
            }
            links[a * k + b] = best;
        }
    }
    let link = |a: usize, b: usize| links[a.min(b) * k + a.max(b)];
    let mut joined = vec![false; k];
    joined[0] = true;
    for _ in 1..k {
        let mut best: Option<(f64, usize, usize, usize)> = None;
        for a in (0..k).filter(|&a| joined[a]) {
            for b in (0..k).filter(|&b| !joined[b]) {
                let (d, i, j) = link(a, b);
                if best.is_none_or(|x| d < x.0) {
                    best = Some((d, i, j, b));
                }
            }
        }
        let Some((d, i, j, b)) = best else { break };
        joined[b] = true;
        g.add_edge(NodeIndex::new(i), NodeIndex::new(j), d);
    }
    g
}

/// Chain distances from waypoint `from` to every waypoint (Dijkstra).
pub fn chain_distances(g: &UnGraph<(), f64>, from: usize) -> Vec<f64> {
    let scores = petgraph::algo::dijkstra(g, NodeIndex::new(from), None, |e| *e.weight());
    (0..g.node_count()).map(|i| scores.get(&NodeIndex::new(i)).copied().unwrap_or(f64::INFINITY)).collect()
}

/// Shortest path from `s` to `e` over the chain graph (Dijkstra: A* with a zero heuristic).
pub fn shortest_path(g: &UnGraph<(), f64>, s: usize, e: usize) -> Vec<usize> {
    let goal = NodeIndex::new(e);
    petgraph::algo::astar(g, NodeIndex::new(s), |n| n == goal, |edge| *edge.weight(), |_| 0.0)
        .map(|(_, path)| path.into_iter().map(|n| n.index()).collect())
        .unwrap_or_else(|| vec![s])
}

fn nearest(wps: &[Waypoint], p: &Point3<f64>, among: impl Iterator<Item = usize>) -> Option<usize> {
    among.min_by(|&a, &b| (wps[a].pos - p).norm().total_cmp(&(wps[b].pos - p).norm()).then(a.cmp(&b)))
}

/// Eq. (11): the region (waypoint indices, ascending) of each UAV.
pub fn partition(wps: &[Waypoint], g: &UnGraph<(), f64>, uavs: &[Point3<f64>]) -> Vec<Vec<usize>> {
    let n = wps.len();
    let mut regions = vec![Vec::new(); uavs.len()];
    if n == 0 || uavs.is_empty() {
        return regions;
    }
    let lambdas: Vec<Vec<f64>> = uavs
        .iter()
        .map(|p| {
            let k = nearest(wps, p, 0..n).expect("n > 0");
            let off = (wps[k].pos - p).norm();
            chain_distances(g, k).into_iter().map(|d| off + d).collect()
        })
        .collect();
    for w in 0..n {
        let mut best = 0;
        for j in 1..uavs.len() {
            if lambdas[j][w] < lambdas[best][w] {
                best = j;
            }
        }
        regions[best].push(w);
    }
    regions
}

/// A trajectory T_j: the waypoints to visit in order (empty: hold position).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plan {
    pub waypoints: Vec<Point3<f64>>,
    /// Indices of the waypoints in the generated set (for reports).
    pub indices: Vec<usize>,
}

/// Algorithm 1 lines 4–11 for all UAVs at once.
pub fn plan_all(wps: &[Waypoint], uavs: &[Point3<f64>]) -> Vec<Plan> {
    plan_all_fires(wps, &[wps.len()], uavs)
}

/// [`plan_all`] over the waypoints of several separate fires (`per_fire[i]` consecutive
/// waypoints each), on [`chain_graph_of_fires`]: the partition divides the fires' whole chain,
/// so each fire gets UAVs as its share of the waypoints and their distances say.
pub fn plan_all_fires(wps: &[Waypoint], per_fire: &[usize], uavs: &[Point3<f64>]) -> Vec<Plan> {
    if wps.is_empty() {
        return vec![Plan::default(); uavs.len()];
    }
    let g = chain_graph_of_fires(wps, per_fire);
    let regions = partition(wps, &g, uavs);
    uavs.iter()
        .zip(&regions)
        .map(|(p, region)| {
            if region.is_empty() {
                // nothing of its own: go where the model and the measurements disagree most
                let k =
                    (0..wps.len()).max_by(|&a, &b| wps[a].d_m.total_cmp(&wps[b].d_m).then(b.cmp(&a))).expect("n > 0");
                return Plan { waypoints: vec![wps[k].pos], indices: vec![k] };
            }
            let s = nearest(wps, p, region.iter().copied()).expect("non-empty");
            let e = end_waypoint(wps, &g, region, s);
            let path = shortest_path(&g, s, e);
            Plan { waypoints: path.iter().map(|&i| wps[i].pos).collect(), indices: path }
        })
        .collect()
}

/// findEndWaypoint: the region's waypoint with the largest d^m, ties (and an all-zero region) by
/// the largest chain distance from the start, then the lowest index; never the start itself
/// unless the region has only it.
pub fn end_waypoint(wps: &[Waypoint], g: &UnGraph<(), f64>, region: &[usize], start: usize) -> usize {
    if region.len() <= 1 {
        return start;
    }
    let dist = chain_distances(g, start);
    let d_tol = 1e-6;
    region
        .iter()
        .copied()
        .filter(|&i| i != start)
        .max_by(|&a, &b| {
            let da = wps[a].d_m;
            let db = wps[b].d_m;
            if (da - db).abs() > d_tol {
                da.total_cmp(&db)
            } else {
                dist[a].total_cmp(&dist[b]).then(b.cmp(&a))
            }
        })
        .unwrap_or(start)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn ring_wps(n: usize, r: f64, d: impl Fn(usize) -> f64) -> Vec<Waypoint> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Waypoint { pos: Point3::new(r * a.cos(), r * a.sin(), 100.0), d_m: d(i) }
            })
            .collect()
    }

    #[test]
    fn several_fires_make_one_graph_linked_at_their_nearest_waypoints() {
        // three fires on a line, 5 km apart: each its own closed chain, linked to its neighbour
        // (a spanning tree: two links, not three)
        let fire = |x: f64| -> Vec<Waypoint> {
            ring_wps(8, 500.0, |_| 0.0)
                .into_iter()
                .map(|w| Waypoint { pos: w.pos + Vector3::new(x, 0.0, 0.0), ..w })
                .collect()
        };
        let wps: Vec<Waypoint> = [0.0, 5000.0, 10_000.0].iter().flat_map(|&x| fire(x)).collect();
        let g = chain_graph_of_fires(&wps, &[8, 8, 8]);
        assert_eq!(g.edge_count(), 3 * 8 + 2);
        let d = chain_distances(&g, 0);
        assert!(d.iter().all(|x| x.is_finite()), "every waypoint reachable");
        // the link from the first fire to the second is between its east point (index 0, at
        // x = 500) and the second's west point (index 12, at x = 4500): 4 km
        let path = shortest_path(&g, 0, 12);
        assert_eq!(path, vec![0, 12]);
        // one fire is the chain graph
        let one = chain_graph_of_fires(&wps[..8], &[8]);
        assert_eq!(one.edge_count(), chain_graph(&wps[..8]).edge_count());
        // the partition gives each UAV near a fire that fire's waypoints, and a fire with no
        // UAV near goes to the UAV whose flight to it is shortest
        let uavs = [Point3::new(0.0, 0.0, 100.0), Point3::new(10_000.0, 0.0, 100.0)];
        let regions = partition(&wps, &g, &uavs);
        assert!(regions[0].iter().all(|&w| w < 16) && regions[1].iter().all(|&w| w >= 8));
        assert_eq!(regions[0].len() + regions[1].len(), 24);
        assert!((0..8).all(|w| regions[0].contains(&w)) && (16..24).all(|w| regions[1].contains(&w)));
        // plans over the fires: one of the UAVs flies to the middle fire where its d^m is large
        let mut hot = wps.clone();
        hot[12].d_m = 50.0;
        let plans = plan_all_fires(&hot, &[8, 8, 8], &uavs);
        assert!(plans.iter().any(|p| p.indices.last() == Some(&12)), "{plans:?}");
        assert!(plans.iter().all(|p| !p.indices.is_empty()));
    }

    #[test]
    fn dijkstra_goes_the_short_way_round() {
        let w = ring_wps(12, 1000.0, |_| 0.0);
        let g = chain_graph(&w);
        assert_eq!(shortest_path(&g, 1, 4), vec![1, 2, 3, 4]);
        assert_eq!(shortest_path(&g, 1, 10), vec![1, 0, 11, 10]);
        let d = chain_distances(&g, 0);
        let side = (w[1].pos - w[0].pos).norm();
        assert!((d[6] - 6.0 * side).abs() < 1e-9 && (d[9] - 3.0 * side).abs() < 1e-9);
    }

    #[test]
    fn partition_of_a_known_ring() {
        // 12 waypoints on a circle, UAV 0 right above waypoint 0 and UAV 1 10 m outside waypoint
        // 6: each gets the half nearer to it along the chain, and 3 and 9 (equal chain distance)
        // go to UAV 0, whose offset is smaller.
        let w = ring_wps(12, 1000.0, |_| 0.0);
        let g = chain_graph(&w);
        let uavs = [Point3::new(1000.0, 0.0, 100.0), Point3::new(-1010.0, 0.0, 100.0)];
        let r = partition(&w, &g, &uavs);
        assert_eq!(r[0], vec![0, 1, 2, 3, 9, 10, 11]);
        assert_eq!(r[1], vec![4, 5, 6, 7, 8]);
        // a UAV farther from its nearest waypoint pays that distance first
        let uavs = [Point3::new(1000.0, 0.0, 100.0), Point3::new(-3000.0, 0.0, 100.0)];
        let r = partition(&w, &g, &uavs);
        assert!(r[1].len() < 5 && r[1].contains(&6));
    }

    #[test]
    fn plan_runs_from_nearest_to_largest_gap() {
        let w = ring_wps(12, 1000.0, |i| if i == 3 { 50.0 } else { 1.0 });
        let p = plan_all(&w, &[Point3::new(1000.0, 0.0, 100.0)]);
        assert_eq!(p[0].indices, vec![0, 1, 2, 3]);
        // all d equal: sweep to the farthest waypoint along the chain
        let w = ring_wps(12, 1000.0, |_| 0.0);
        let p = plan_all(&w, &[Point3::new(1000.0, 0.0, 100.0)]);
        assert_eq!(p[0].indices.len(), 7);
        assert_eq!(*p[0].indices.last().unwrap(), 6);
    }

    #[test]
    fn more_uavs_than_waypoints_and_start_at_end() {
        let w = ring_wps(3, 100.0, |i| i as f64);
        let uavs: Vec<_> = (0..5).map(|k| Point3::new(100.0 + k as f64, 0.0, 100.0)).collect();
        let p = plan_all(&w, &uavs);
        assert_eq!(p.len(), 5);
        assert!(p.iter().all(|p| !p.waypoints.is_empty()));
        // UAV 0 owns everything; it starts at 0 and ends at the largest d (2), not at itself
        assert_eq!(*p[0].indices.last().unwrap(), 2);
        // the others fly to the overall worst waypoint
        assert!(p[1..].iter().all(|p| p.indices == vec![2]));
        assert!(plan_all(&[], &uavs).iter().all(|p| p.waypoints.is_empty()));
    }
}
