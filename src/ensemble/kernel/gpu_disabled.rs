//! Stand-in for the wgpu backend in a build without the `gpu` feature: a `GpuKernel` that
//! cannot be built, with the real one's API, so callers need no `cfg`.

use super::land::LandInput;
use super::{AdapterSummary, HuygensKernel, KernelCost, KernelInput, LandscapeKernel};
use crate::error::Result;

/// No value of this type exists.
pub enum GpuKernel {}

/// No adapters without the `gpu` feature.
pub fn list_adapters() -> Vec<AdapterSummary> {
    Vec::new()
}

impl GpuKernel {
    /// Always an error: this binary has no GPU support.
    pub fn new(_allow_cpu: bool) -> std::result::Result<Self, String> {
        Err("this binary was built without the `gpu` feature".into())
    }
    pub fn summary(&self) -> AdapterSummary {
        match *self {}
    }
    pub fn max_chunk_vertices(&self) -> usize {
        match *self {}
    }
    pub fn set_max_chunk_vertices(&mut self, _n: usize) {
        match *self {}
    }
}

impl HuygensKernel for GpuKernel {
    fn run(&mut self, _: &KernelInput, _: &mut Vec<[f32; 2]>, _: u32) -> Result<KernelCost> {
        match *self {}
    }
}

impl LandscapeKernel for GpuKernel {
    fn run_landscape(&mut self, _: &KernelInput, _: &LandInput, _: &mut Vec<[f32; 2]>, _: u32) -> Result<KernelCost> {
        match *self {}
    }
}
