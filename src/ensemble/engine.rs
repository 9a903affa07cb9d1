//! Stepping an ensemble: the Huygens kernel on the chosen backend over all vertices of all
//! members at once, then the topology work (clipping, rediscretisation) on the CPU, rayon over
//! members. Timings are kept per phase.

use crate::ensemble::cpu;
use crate::ensemble::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use crate::ensemble::topology::finish_step_fast;
use crate::error::{Error, Result};
use crate::fire::StepParams;
use crate::math::{pt, Point};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Which backend the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackendChoice {
    /// A real GPU when there is one (not a CPU-type adapter such as lavapipe), else the CPU.
    Auto,
    /// rayon on the CPU.
    Cpu,
    /// Any wgpu adapter, lavapipe included; an error when there is none.
    Gpu,
}

impl BackendChoice {
    /// Parse `auto|cpu|gpu`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "auto" => Some(Self::Auto),
            "cpu" => Some(Self::Cpu),
            "gpu" => Some(Self::Gpu),
            _ => None,
        }
    }
}

/// What we know of the adapter a backend runs on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdapterSummary {
    pub name: String,
    /// wgpu's device type: DiscreteGpu, IntegratedGpu, VirtualGpu, Cpu, Other.
    pub device_type: String,
    pub backend: String,
    pub driver: String,
}

/// The backend in use, chosen at run time.
pub enum Backend {
    Cpu,
    #[cfg(feature = "gpu")]
    Gpu(Box<crate::ensemble::gpu::GpuKernel>),
}

impl std::fmt::Debug for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Backend::{}", self.name())
    }
}

impl Backend {
    /// Resolve a choice. Returns the backend and, for `auto` falling back to the CPU, a one-line
    /// notice saying why.
    pub fn select(choice: BackendChoice) -> Result<(Backend, Option<String>)> {
        match choice {
            BackendChoice::Cpu => Ok((Backend::Cpu, None)),
            #[cfg(feature = "gpu")]
            BackendChoice::Auto => match crate::ensemble::gpu::GpuKernel::new(false) {
                Ok(k) => Ok((Backend::Gpu(Box::new(k)), None)),
                Err(why) => Ok((Backend::Cpu, Some(format!("backend auto: using the CPU ({why})")))),
            },
            #[cfg(feature = "gpu")]
            BackendChoice::Gpu => match crate::ensemble::gpu::GpuKernel::new(true) {
                Ok(k) => Ok((Backend::Gpu(Box::new(k)), None)),
                Err(why) => Err(Error::usage("--backend gpu", format!("no usable GPU adapter: {why}"))),
            },
            #[cfg(not(feature = "gpu"))]
            BackendChoice::Auto => {
                Ok((Backend::Cpu, Some("backend auto: using the CPU (built without the `gpu` feature)".into())))
            }
            #[cfg(not(feature = "gpu"))]
            BackendChoice::Gpu => Err(Error::usage("--backend gpu", "this binary was built without the `gpu` feature")),
        }
    }

    /// `cpu` or `gpu`.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            #[cfg(feature = "gpu")]
            Backend::Gpu(_) => "gpu",
        }
    }

    /// The adapter of a GPU backend.
    pub fn adapter(&self) -> Option<AdapterSummary> {
        match self {
            Backend::Cpu => None,
            #[cfg(feature = "gpu")]
            Backend::Gpu(k) => Some(k.summary()),
        }
    }
}

/// Seconds spent per phase (summed over steps).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// The Huygens kernel: GPU timestamps when the device has them, else the wall time of the
    /// dispatch; on the CPU backend the rayon kernel.
    pub kernel_s: f64,
    /// Host → device copies (vertices, members, fields).
    pub upload_s: f64,
    /// Device → host copies of the moved vertices.
    pub download_s: f64,
    /// Clipping and rediscretisation (rayon over members), with the f32 ↔ f64 conversions.
    pub topology_s: f64,
    /// Packing rings into the struct-of-arrays batch.
    pub pack_s: f64,
    /// Sampling the input fields onto the kernel grid.
    pub fields_s: f64,
    /// True when `kernel_s` came from GPU timestamp queries.
    pub kernel_from_timestamps: bool,
}

impl Timings {
    /// Sum of the phases.
    pub fn total_s(&self) -> f64 {
        self.kernel_s + self.upload_s + self.download_s + self.topology_s + self.pack_s + self.fields_s
    }
}

/// What one kernel run cost, as a backend reports it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KernelCost {
    pub kernel_s: f64,
    pub upload_s: f64,
    pub download_s: f64,
    pub from_timestamps: bool,
}

/// A batch of members, each a CCW ring, stepped together.
#[derive(Debug, Clone)]
pub struct Ensemble {
    /// Absolute position (m) of the local origin of the f32 frame.
    pub origin: Point,
    /// Each member's ring, local frame, f32.
    pub rings: Vec<Vec<[f32; 2]>>,
    /// Each member's perturbation.
    pub members: Vec<Member32>,
    /// Correlated R noise (members × nodes), if on.
    pub noise: Option<NoiseLattice>,
    /// Inputs the kernel samples.
    pub grid: FieldGrid,
    /// Bumped whenever `grid` changes, so a GPU backend re-uploads it.
    pub grid_version: u64,
    /// Δt, LB cap, Ω, domain.
    pub step_params: StepParams,
    /// Time, min.
    pub t_min: f64,
    /// Steps taken.
    pub steps_done: usize,
    pub timings: Timings,
    /// Vertex-steps done (sum over steps of the vertex count).
    pub vertex_steps: u64,
    batch: Batch,
    moved: Vec<[f32; 2]>,
}

impl Ensemble {
    /// Every member starts from `start` (absolute m, made CCW) at `t_min`.
    pub fn new(
        start: &[Point],
        t_min: f64,
        origin: Point,
        members: Vec<Member32>,
        noise: Option<NoiseLattice>,
        grid: FieldGrid,
        step_params: StepParams,
    ) -> Self {
        let mut ring = start.to_vec();
        crate::geometry::make_ccw(&mut ring);
        let local: Vec<[f32; 2]> = ring.iter().map(|p| [(p.x - origin.x) as f32, (p.y - origin.y) as f32]).collect();
        let rings = vec![local; members.len()];
        Self {
            origin,
            rings,
            members,
            noise,
            grid,
            grid_version: 0,
            step_params,
            t_min,
            steps_done: 0,
            timings: Timings::default(),
            vertex_steps: 0,
            batch: Batch::default(),
            moved: Vec::new(),
        }
    }

    /// Replace the input grid.
    pub fn set_grid(&mut self, grid: FieldGrid) {
        if grid != self.grid {
            self.grid = grid;
            self.grid_version += 1;
        }
    }

    /// The uniform parameters of the kernel (vertex count and row stride set by the backend).
    pub fn kernel_params(&self) -> StepParams32 {
        let n = self.noise.as_ref();
        StepParams32 {
            vertex_count: self.batch.vertices() as u32,
            dt_min: (self.step_params.dt_s / 60.0) as f32,
            lb_max: self.step_params.lb_max as f32,
            field_nx: self.grid.nx,
            field_ny: self.grid.ny,
            field_x0_m: self.grid.x0_m,
            field_y0_m: self.grid.y0_m,
            field_cell_m: self.grid.cell_m,
            noise_nx: n.map_or(2, |n| n.nx),
            noise_ny: n.map_or(2, |n| n.ny),
            noise_x0_m: n.map_or(0.0, |n| n.x0_m),
            noise_y0_m: n.map_or(0.0, |n| n.y0_m),
            noise_spacing_m: n.map_or(1.0, |n| n.spacing_m),
            noise_on: n.is_some() as u32,
            row_stride: 0,
            _pad: 0,
        }
    }

    /// Pack the rings into the batch.
    pub fn pack(&mut self) {
        let t = Instant::now();
        self.batch.repack(&self.rings);
        self.timings.pack_s += t.elapsed().as_secs_f64();
    }

    /// The packed batch (after [`Self::pack`]).
    pub fn batch(&self) -> &Batch {
        &self.batch
    }

    /// Positions after the last kernel run.
    pub fn moved(&self) -> &[[f32; 2]] {
        &self.moved
    }

    /// Run the kernel `repeats` times on the packed batch (the result lands in `moved`; the
    /// rings are not changed). Benches use repeats > 1 to time the kernel alone.
    pub fn run_kernel(&mut self, backend: &mut Backend, repeats: u32) -> Result<()> {
        let params = self.kernel_params();
        let cost = match backend {
            Backend::Cpu => {
                let t = Instant::now();
                for _ in 0..repeats.max(1) {
                    cpu::huygens::huygens_step(
                        &self.batch,
                        &self.members,
                        &params,
                        &self.grid,
                        self.noise.as_ref(),
                        &mut self.moved,
                    );
                }
                KernelCost { kernel_s: t.elapsed().as_secs_f64(), ..Default::default() }
            }
            #[cfg(feature = "gpu")]
            Backend::Gpu(k) => k.step(
                &self.batch,
                &self.members,
                &params,
                (&self.grid, self.grid_version),
                self.noise.as_ref(),
                &mut self.moved,
                repeats.max(1),
            )?,
        };
        self.timings.kernel_s += cost.kernel_s;
        self.timings.upload_s += cost.upload_s;
        self.timings.download_s += cost.download_s;
        self.timings.kernel_from_timestamps = cost.from_timestamps;
        Ok(())
    }

    /// One full step: pack, kernel, topology.
    pub fn step(&mut self, backend: &mut Backend) -> Result<()> {
        self.pack();
        self.run_kernel(backend, 1)?;
        self.vertex_steps += self.batch.vertices() as u64;
        self.topology()?;
        self.steps_done += 1;
        self.t_min += self.step_params.dt_s / 60.0;
        Ok(())
    }

    /// Clip and rediscretise every member's moved ring (rayon over members).
    fn topology(&mut self) -> Result<()> {
        let t = Instant::now();
        if self.moved.len() != self.batch.vertices() {
            return Err(Error::Runtime(format!(
                "ensemble: kernel returned {} positions for {} vertices",
                self.moved.len(),
                self.batch.vertices()
            )));
        }
        let (o, p, batch, moved) = (self.origin, self.step_params, &self.batch, &self.moved);
        self.rings.par_iter_mut().enumerate().for_each(|(m, ring)| {
            let r = batch.member_range(m);
            let abs: Vec<Point> = moved[r].iter().map(|q| pt(o.x + q[0] as f64, o.y + q[1] as f64)).collect();
            if let Some(next) = finish_step_fast(abs, &p) {
                ring.clear();
                ring.extend(next.iter().map(|q| [(q.x - o.x) as f32, (q.y - o.y) as f32]));
            }
        });
        self.timings.topology_s += t.elapsed().as_secs_f64();
        Ok(())
    }

    /// Member `m`'s ring in absolute metres.
    pub fn ring_abs(&self, m: usize) -> Vec<Point> {
        self.rings[m].iter().map(|q| pt(self.origin.x + q[0] as f64, self.origin.y + q[1] as f64)).collect()
    }

    /// Total vertices now.
    pub fn vertex_count(&self) -> usize {
        self.rings.iter().map(Vec::len).sum()
    }
}
