//! The Huygens kernel (paper eq. 2–3 over every vertex of every member) and its backends, side
//! by side: the WGSL shader (`huygens.wgsl`), its buffer layout ([`layout`]), its CPU mirror
//! ([`cpu`], the same f32 math over rayon), the wgpu backend ([`gpu`]) and the check of one
//! against the other ([`verify`]). The shader's second entry point, `huygens_landscape`
//! (Rothermel surface and crown fire per vertex on a landscape), has its buffers and CPU
//! mirror in [`land`] and runs through [`LandscapeKernel`].
//!
//! The backend is chosen at run time by the [`Backend`] enum; both implement [`HuygensKernel`].
//! The `gpu` cargo feature is gated here and only here: without it [`gpu`] is a stand-in whose
//! `GpuKernel` cannot be built (so `--backend gpu` says the binary has no GPU support, `auto`
//! falls back to the CPU) and nothing else in the crate needs a `cfg`.

pub mod cpu;
#[cfg(feature = "gpu")]
pub mod gpu;
#[cfg(not(feature = "gpu"))]
#[path = "gpu_disabled.rs"]
pub mod gpu;
pub mod land;
pub mod layout;
pub mod verify;

use crate::error::{Error, Result};
use layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use serde::Serialize;
use std::time::Instant;

/// The WGSL source of the Huygens kernel.
pub const HUYGENS_WGSL: &str = include_str!("huygens.wgsl");

/// What one kernel run cost, as a backend reports it (seconds).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KernelCost {
    pub kernel_s: f64,
    pub upload_s: f64,
    pub download_s: f64,
    /// True when `kernel_s` came from GPU timestamp queries (the last run's say).
    pub from_timestamps: bool,
}

impl std::ops::AddAssign for KernelCost {
    fn add_assign(&mut self, rhs: Self) {
        self.kernel_s += rhs.kernel_s;
        self.upload_s += rhs.upload_s;
        self.download_s += rhs.download_s;
        self.from_timestamps = rhs.from_timestamps;
    }
}

/// What one kernel run reads: the packed vertices, the members' perturbations, the uniform
/// parameters, the input grid with its version (a GPU backend re-uploads it only when the
/// version changes) and the optional noise lattice.
#[derive(Debug, Clone, Copy)]
pub struct KernelInput<'a> {
    pub batch: &'a Batch,
    pub members: &'a [Member32],
    pub params: &'a StepParams32,
    pub grid: (&'a FieldGrid, u64),
    pub noise: Option<&'a NoiseLattice>,
}

/// One Huygens step of every vertex of a packed batch into `out` (resized to fit), run
/// `repeats` times (benches time the kernel alone that way).
pub trait HuygensKernel {
    fn run(&mut self, input: &KernelInput, out: &mut Vec<[f32; 2]>, repeats: u32) -> Result<KernelCost>;
}

/// One Huygens step on a landscape (`huygens_landscape`: Rothermel surface fire per vertex at each
/// member's moistures, see [`land`]); `input.grid` holds the wind, its R channel unused.
pub trait LandscapeKernel {
    fn run_landscape(
        &mut self,
        input: &KernelInput,
        land: &land::LandInput,
        out: &mut Vec<[f32; 2]>,
        repeats: u32,
    ) -> Result<KernelCost>;
}

impl LandscapeKernel for CpuKernel {
    fn run_landscape(
        &mut self,
        input: &KernelInput,
        land: &land::LandInput,
        out: &mut Vec<[f32; 2]>,
        repeats: u32,
    ) -> Result<KernelCost> {
        let t = Instant::now();
        for _ in 0..repeats.max(1) {
            land::huygens_step_landscape(
                input.batch,
                input.members,
                input.params,
                input.grid.0,
                input.noise,
                land,
                out,
            );
        }
        Ok(KernelCost { kernel_s: t.elapsed().as_secs_f64(), ..Default::default() })
    }
}

/// The CPU mirror as a kernel.
#[derive(Debug, Clone, Copy, Default)]
pub struct CpuKernel;

impl HuygensKernel for CpuKernel {
    fn run(&mut self, input: &KernelInput, out: &mut Vec<[f32; 2]>, repeats: u32) -> Result<KernelCost> {
        let t = Instant::now();
        for _ in 0..repeats.max(1) {
            cpu::huygens_step(input.batch, input.members, input.params, input.grid.0, input.noise, out);
        }
        Ok(KernelCost { kernel_s: t.elapsed().as_secs_f64(), ..Default::default() })
    }
}

/// Which backend the user asked for (`--backend`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// A real GPU when there is one (not a CPU-type adapter such as lavapipe), else the CPU.
    Auto,
    /// rayon on the CPU.
    Cpu,
    /// Any wgpu adapter, lavapipe included; an error when there is none.
    Gpu,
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
    Gpu(Box<gpu::GpuKernel>),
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
            BackendChoice::Auto => match gpu::GpuKernel::new(false) {
                Ok(k) => Ok((Backend::Gpu(Box::new(k)), None)),
                Err(why) => Ok((Backend::Cpu, Some(format!("backend auto: using the CPU ({why})")))),
            },
            BackendChoice::Gpu => match gpu::GpuKernel::new(true) {
                Ok(k) => Ok((Backend::Gpu(Box::new(k)), None)),
                Err(why) => Err(Error::usage("--backend gpu", format!("no usable GPU adapter: {why}"))),
            },
        }
    }

    /// `cpu` or `gpu`.
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Gpu(_) => "gpu",
        }
    }

    /// The adapter of a GPU backend.
    pub fn adapter(&self) -> Option<AdapterSummary> {
        match self {
            Backend::Cpu => None,
            Backend::Gpu(k) => Some(k.summary()),
        }
    }
}

impl HuygensKernel for Backend {
    fn run(&mut self, input: &KernelInput, out: &mut Vec<[f32; 2]>, repeats: u32) -> Result<KernelCost> {
        match self {
            Backend::Cpu => CpuKernel.run(input, out, repeats),
            Backend::Gpu(k) => k.run(input, out, repeats),
        }
    }
}

impl LandscapeKernel for Backend {
    fn run_landscape(
        &mut self,
        input: &KernelInput,
        land: &land::LandInput,
        out: &mut Vec<[f32; 2]>,
        repeats: u32,
    ) -> Result<KernelCost> {
        match self {
            Backend::Cpu => CpuKernel.run_landscape(input, land, out, repeats),
            Backend::Gpu(k) => k.run_landscape(input, land, out, repeats),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shader is the one second copy of the Huygens step: same LB curve, same HB form.
    #[test]
    fn the_shader_uses_the_same_curve() {
        let wgsl = HUYGENS_WGSL;
        let [k0, k1, k2, k3, k4] = crate::fire::ellipse::LB_COEFFICIENTS;
        let line = format!("{k0} * exp({k1} * u) + {k2} * exp(-{k3} * u) - {k4}");
        assert!(wgsl.contains(&line), "huygens.wgsl no longer has `{line}`");
        assert!(wgsl.contains("let hb = (lb + r) * (lb + r);"), "huygens.wgsl: HB form differs from f32 head_to_back");
        assert!(
            wgsl.contains("let inv_d = 1.0 / sqrt(d2);"),
            "huygens.wgsl: eq. 3 no longer divides by D as f32 div_by does"
        );
    }
}
