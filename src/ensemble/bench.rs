//! Timing the backends: member-vertex-steps per second of the Huygens kernel alone and of the
//! whole step (pack, kernel, transfers, topology), over a sweep of members × vertices.
//!
//! The ensemble of a case: `members` members of the paper's random fields (μ_R = 30 m/min,
//! default perturbations with correlated noise), each starting from a regular polygon of
//! `vertices` vertices 30 m apart (0.6 Ω, so rediscretisation keeps the count about constant
//! over a few steps).

use crate::ensemble::engine::Ensemble;
use crate::ensemble::fields::sample_grid;
use crate::ensemble::kernel::Backend;
use crate::ensemble::perturb::{draw_member, draw_noise, PerturbationSpec};
use crate::error::Result;
use crate::field::paper::{generate, PaperFieldParams};
use crate::fire::StepParams;
use crate::geometry::regular_polygon;
use crate::math::pt;
use serde::Serialize;
use std::time::Instant;

/// Bytes the kernel must move per vertex: position and member index in, position out
/// (neighbour positions, member offsets, members and fields come from cache).
pub const KERNEL_BYTES_PER_VERTEX: f64 = 8.0 + 4.0 + 8.0;

/// One measured case.
#[derive(Debug, Clone, Serialize)]
pub struct BenchRow {
    /// `cpu-1`, `cpu-all` or `gpu`.
    pub mode: String,
    pub threads: usize,
    pub adapter: Option<String>,
    pub members: usize,
    pub vertices: usize,
    pub steps: usize,
    /// Kernel alone: seconds and member-vertex-steps per second.
    pub kernel_s: f64,
    pub kernel_mvs_per_s: f64,
    /// Effective bandwidth of the kernel at [`KERNEL_BYTES_PER_VERTEX`], GB/s.
    pub kernel_gb_per_s: f64,
    pub kernel_from_timestamps: bool,
    /// Whole steps: seconds and member-vertex-steps per second.
    pub e2e_s: f64,
    pub e2e_mvs_per_s: f64,
    /// Split of the end-to-end time, s.
    pub e2e_kernel_s: f64,
    pub e2e_transfer_s: f64,
    pub e2e_topology_s: f64,
    pub e2e_pack_s: f64,
}

/// The ensemble of a bench case.
pub fn bench_ensemble(members: usize, vertices: usize, seed: u64) -> Ensemble {
    let step = StepParams::default();
    let g = step.domain_m;
    let params = PaperFieldParams { ros_mean_m_per_min: Some(30.0), ..Default::default() };
    let fields = generate(seed, g, 120.0, &params);
    let spacing_m = 30.0;
    let radius = spacing_m * vertices as f64 / std::f64::consts::TAU;
    let c = pt(g / 2.0, g / 2.0);
    let ring = regular_polygon(c, radius, vertices.max(3));
    let spec = PerturbationSpec::default();
    let ms = (0..members as u64).map(|m| draw_member(&spec, seed, m).to_gpu()).collect();
    let noise = draw_noise(&spec, seed, members, -c.x, -c.y, g, g);
    let grid = sample_grid(&fields.inputs, c, g, 50.0, 0.0);
    Ensemble::new(&ring, 0.0, c, ms, noise, grid, step)
}

/// Measure one case on `backend` (the caller picks the thread pool).
pub fn bench_case(backend: &mut Backend, members: usize, vertices: usize, steps: usize, seed: u64) -> Result<BenchRow> {
    let steps = steps.max(1);
    // kernel alone: one warm-up, then `steps` dispatches of the same batch
    let mut ens = bench_ensemble(members, vertices, seed);
    ens.pack();
    ens.run_kernel(backend, 1)?;
    ens.timings = Default::default();
    let t = Instant::now();
    ens.run_kernel(backend, steps as u32)?;
    let wall = t.elapsed().as_secs_f64();
    let kernel_s =
        if ens.timings.kernel_from_timestamps { ens.timings.kernel_s } else { ens.timings.kernel_s.min(wall) };
    let kernel_ts = ens.timings.kernel_from_timestamps;
    let mvs = (ens.packed_vertices() * steps) as f64;

    // whole steps, after one warm-up step
    let mut ens = bench_ensemble(members, vertices, seed);
    ens.step(backend)?;
    ens.timings = Default::default();
    ens.vertex_steps = 0;
    let t = Instant::now();
    for _ in 0..steps {
        ens.step(backend)?;
    }
    let e2e_s = t.elapsed().as_secs_f64();
    let tm = ens.timings;
    Ok(BenchRow {
        mode: backend.name().into(),
        threads: rayon::current_num_threads(),
        adapter: backend.adapter().map(|a| format!("{} ({})", a.name, a.device_type)),
        members,
        vertices,
        steps,
        kernel_s,
        kernel_mvs_per_s: mvs / kernel_s.max(1e-12),
        kernel_gb_per_s: mvs * KERNEL_BYTES_PER_VERTEX / kernel_s.max(1e-12) / 1e9,
        kernel_from_timestamps: kernel_ts,
        e2e_s,
        e2e_mvs_per_s: ens.vertex_steps as f64 / e2e_s.max(1e-12),
        e2e_kernel_s: tm.kernel_s,
        e2e_transfer_s: tm.upload_s + tm.download_s,
        e2e_topology_s: tm.topology_s,
        e2e_pack_s: tm.pack_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_case_counts_work() {
        let mut b = Backend::Cpu;
        let r = bench_case(&mut b, 4, 64, 2, 1).unwrap();
        assert_eq!((r.members, r.vertices, r.steps), (4, 64, 2));
        assert!(r.kernel_mvs_per_s > 0.0 && r.e2e_mvs_per_s > 0.0);
        assert!(r.e2e_topology_s > 0.0 && r.e2e_transfer_s == 0.0);
    }
}
