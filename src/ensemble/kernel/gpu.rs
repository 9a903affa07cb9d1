//! The wgpu backend: `huygens.wgsl` over all vertices of all members per dispatch.
//!
//! Buffers persist between steps and grow as needed; the input grid, the members and the noise
//! lattice are uploaded only when they change. Each step is three submissions so the timing
//! split is clean: upload, kernel (GPU timestamps when the adapter has them), download.
//! Batches larger than one storage binding allows, or than the dispatch limits, run in chunks of
//! whole members; more than 65535 workgroups dispatch in 2-D.

use super::land::{LandInput, LandParams32, LandscapeLayers, MemberMoisture32};
use super::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use super::{AdapterSummary, HuygensKernel, KernelCost, KernelInput, LandscapeKernel, HUYGENS_WGSL};
use crate::error::{Error, Result};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use wgpu::util::DeviceExt;

const WORKGROUP: u32 = 256;
const POLL_TIMEOUT: Duration = Duration::from_secs(60);

/// List the adapters wgpu can see: (summary, is a real GPU).
pub fn list_adapters() -> Vec<AdapterSummary> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
        .iter()
        .map(|a| summary(&a.get_info()))
        .collect()
}

fn summary(info: &wgpu::AdapterInfo) -> AdapterSummary {
    AdapterSummary {
        name: info.name.clone(),
        device_type: format!("{:?}", info.device_type),
        backend: format!("{:?}", info.backend),
        driver: format!("{} {}", info.driver, info.driver_info).trim().to_string(),
    }
}

fn rank(t: wgpu::DeviceType) -> u32 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 5,
        wgpu::DeviceType::IntegratedGpu => 4,
        wgpu::DeviceType::VirtualGpu => 3,
        wgpu::DeviceType::Other => 2,
        wgpu::DeviceType::Cpu => 1,
    }
}

struct VertexBuffers {
    capacity: usize,
    pos: wgpu::Buffer,
    member: wgpu::Buffer,
    out: wgpu::Buffer,
    readback: wgpu::Buffer,
}

struct Timestamps {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f64,
}

/// A device, the compiled kernel and its buffers.
pub struct GpuKernel {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    max_chunk_vertices: usize,
    max_workgroups: u32,
    vertex: Option<VertexBuffers>,
    offsets: Option<wgpu::Buffer>,
    members: Option<(wgpu::Buffer, Vec<Member32>)>,
    field: Option<(wgpu::Buffer, u64)>,
    noise: Option<(wgpu::Buffer, Vec<f32>)>,
    timestamps: Option<Timestamps>,
    error: Arc<Mutex<Option<String>>>,
    /// The shader module, for the landscape pipeline.
    module: wgpu::ShaderModule,
    /// The `huygens_landscape` entry point and its buffers, built on its first run (so a
    /// paper-fields run never compiles it).
    land_pipeline: Option<(wgpu::ComputePipeline, wgpu::BindGroupLayout)>,
    land: Option<LandBuffers>,
}

/// The landscape mode's buffers: its uniform, the layers (with their version) and the members'
/// moistures.
struct LandBuffers {
    uniform: wgpu::Buffer,
    fuel_table: wgpu::Buffer,
    cells: wgpu::Buffer,
    version: u64,
    moisture: (wgpu::Buffer, Vec<MemberMoisture32>),
    /// The members' bed rows (fuel swaps), or one placeholder word.
    bed_rows: (wgpu::Buffer, Vec<u32>),
}

impl GpuKernel {
    /// Open the best adapter. With `allow_cpu` false, CPU-type adapters (lavapipe) are refused:
    /// they are slower than the rayon backend. The error says why nothing was usable.
    pub fn new(allow_cpu: bool) -> std::result::Result<Self, String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        if adapters.is_empty() {
            return Err("wgpu found no adapter (no Vulkan/GL driver)".into());
        }
        let mut best: Option<wgpu::Adapter> = None;
        for a in adapters {
            let t = a.get_info().device_type;
            if !allow_cpu && t == wgpu::DeviceType::Cpu {
                continue;
            }
            if best.as_ref().is_none_or(|b| rank(t) > rank(b.get_info().device_type)) {
                best = Some(a);
            }
        }
        let Some(adapter) = best else {
            return Err("only CPU-type adapters (e.g. lavapipe), which are slower than the CPU backend".into());
        };
        Self::from_adapter(adapter)
    }

    /// Open a device on `adapter` and compile the kernel.
    // Long by design: wgpu's device, pipeline, layout and timestamp setup, each a short block with no logic to split out.
    pub fn from_adapter(adapter: wgpu::Adapter) -> std::result::Result<Self, String> {
        let info = adapter.get_info();
        let want = wgpu::Features::TIMESTAMP_QUERY;
        let features = adapter.features() & want;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("firefront ensemble"),
            required_features: features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| format!("cannot open a device on {}: {e}", info.name))?;
        let error = Arc::new(Mutex::new(None::<String>));
        let sink = error.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut g = sink.lock().unwrap_or_else(|p| p.into_inner());
            if g.is_none() {
                *g = Some(e.to_string());
            }
        }));
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("huygens.wgsl"),
            source: wgpu::ShaderSource::Wgsl(HUYGENS_WGSL.into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("huygens_step"),
            layout: None,
            module: &module,
            entry_point: Some("huygens_step"),
            compilation_options: Default::default(),
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("the Huygens kernel does not compile on {}: {e}", info.name));
        }
        let layout = pipeline.get_bind_group_layout(0);
        let limits = device.limits();
        let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size).min(u32::MAX as u64);
        // 8 bytes per vertex in the largest per-vertex binding (positions, output).
        let max_chunk_vertices = (binding as usize / 8).max(WORKGROUP as usize);
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("params"),
            size: std::mem::size_of::<StepParams32>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY).then(|| Timestamps {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("kernel timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamp resolve"),
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamp readback"),
                size: 16,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            period_ns: queue.get_timestamp_period() as f64,
        });
        Ok(Self {
            device,
            queue,
            info,
            pipeline,
            layout,
            uniform,
            max_chunk_vertices,
            max_workgroups: limits.max_compute_workgroups_per_dimension.max(1),
            vertex: None,
            offsets: None,
            members: None,
            field: None,
            noise: None,
            timestamps,
            error,
            module,
            land_pipeline: None,
            land: None,
        })
    }

    /// The adapter in words.
    pub fn summary(&self) -> AdapterSummary {
        summary(&self.info)
    }

    /// The adapter's wgpu info.
    pub fn info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// The largest chunk, in vertices.
    pub fn max_chunk_vertices(&self) -> usize {
        self.max_chunk_vertices
    }

    /// Cap the chunk size (tests use it to exercise chunking).
    pub fn set_max_chunk_vertices(&mut self, n: usize) {
        self.max_chunk_vertices = n.max(1);
    }

    fn check_error(&self) -> Result<()> {
        let mut g = self.error.lock().unwrap_or_else(|p| p.into_inner());
        match g.take() {
            Some(e) => Err(Error::Runtime(format!("GPU error on {}: {e}", self.info.name))),
            None => Ok(()),
        }
    }

    fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::Wait { submission_index: None, timeout: Some(POLL_TIMEOUT) })
            .map_err(|e| Error::Runtime(format!("GPU wait on {} failed: {e}", self.info.name)))?;
        self.check_error()
    }

    fn storage(&self, label: &str, size: u64, extra: wgpu::BufferUsages) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(16).next_multiple_of(16),
            usage: wgpu::BufferUsages::STORAGE | extra,
            mapped_at_creation: false,
        })
    }

    fn ensure_vertex_capacity(&mut self, n: usize) {
        if self.vertex.as_ref().is_some_and(|v| v.capacity >= n) {
            return;
        }
        let cap = (n + n / 2).clamp(1024, self.max_chunk_vertices.max(n));
        let b8 = 8 * cap as u64;
        let dst = wgpu::BufferUsages::COPY_DST;
        self.vertex = Some(VertexBuffers {
            capacity: cap,
            pos: self.storage("pos", b8, dst),
            member: self.storage("vertex_member", 4 * cap as u64, dst),
            out: self.storage("out_pos", b8, wgpu::BufferUsages::COPY_SRC),
            readback: self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: b8,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
        });
    }

    /// Upload what changed of members, grid and noise. Returns true if anything was written.
    fn upload_shared(&mut self, members: &[Member32], grid: (&FieldGrid, u64), noise: Option<&NoiseLattice>) -> bool {
        let mut wrote = false;
        let init = |label: &str, bytes: &[u8], d: &wgpu::Device| {
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: if bytes.len() < 16 { &[0u8; 16][..] } else { bytes },
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            })
        };
        if self.members.as_ref().is_none_or(|(_, m)| m.as_slice() != members) {
            let buf = init("members", bytemuck::cast_slice(members), &self.device);
            self.members = Some((buf, members.to_vec()));
            wrote = true;
        }
        if self.field.as_ref().is_none_or(|(_, v)| *v != grid.1) {
            let buf = init("field", bytemuck::cast_slice(&grid.0.cells), &self.device);
            self.field = Some((buf, grid.1));
            wrote = true;
        }
        let factors: &[f32] = noise.map_or(&[1.0, 1.0, 1.0, 1.0], |n| &n.factors);
        if self.noise.as_ref().is_none_or(|(_, f)| f.as_slice() != factors) {
            let buf = init("noise", bytemuck::cast_slice(factors), &self.device);
            self.noise = Some((buf, factors.to_vec()));
            wrote = true;
        }
        wrote
    }

    /// Upload the landscape's layers when their version changed, its uniform, and the members'
    /// moistures when they changed.
    fn upload_land(&mut self, land: &LandInput) -> Result<()> {
        if self.land_pipeline.is_none() {
            let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
            let pipeline = self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("huygens_landscape"),
                layout: None,
                module: &self.module,
                entry_point: Some("huygens_landscape"),
                compilation_options: Default::default(),
                cache: None,
            });
            if let Some(e) = pollster::block_on(scope.pop()) {
                return Err(Error::Runtime(format!(
                    "the landscape Huygens kernel does not compile on {}: {e}",
                    self.info.name
                )));
            }
            let layout = pipeline.get_bind_group_layout(0);
            self.land_pipeline = Some((pipeline, layout));
        }
        let (layers, version): (&LandscapeLayers, u64) = land.layers;
        if layers.params.fuel_swaps != 0
            && land.bed_rows.len() < land.moisture.len() / layers.moisture_groups() * layers.fuel_table.len()
        {
            // (the shader would read past them: the CPU mirror then burns the mapped rows)
            return Err(Error::Runtime("fuel swaps without every member's bed rows".into()));
        }
        // the layers and the members' moistures are bound whole (not chunked as vertices are)
        let limits = self.device.limits();
        let binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        for (what, bytes) in [
            ("the members' moisture sets", std::mem::size_of_val(land.moisture)),
            ("the members' fuel swaps", std::mem::size_of_val(land.bed_rows)),
            ("the landscape's cells", std::mem::size_of_val(layers.cells.as_slice())),
            ("the fuel table", std::mem::size_of_val(layers.fuel_table.as_slice())),
        ] {
            if bytes as u64 > binding {
                return Err(Error::Runtime(format!(
                    "{what} ({bytes} B) exceed one storage binding of {} ({binding} B): fewer members, fewer fuel \
                     models learned apart, or the CPU backend",
                    self.info.name
                )));
            }
        }
        let init = |label: &str, bytes: &[u8], usage: wgpu::BufferUsages, d: &wgpu::Device| {
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: if bytes.len() < 16 { &[0u8; 16][..] } else { bytes },
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
        };
        let storage = wgpu::BufferUsages::STORAGE;
        if self.land.as_ref().is_none_or(|l| l.version != version) {
            let d = &self.device;
            self.land = Some(LandBuffers {
                uniform: init("land params", bytemuck::bytes_of(&layers.params), wgpu::BufferUsages::UNIFORM, d),
                fuel_table: init("fuel table", bytemuck::cast_slice(&layers.fuel_table), storage, d),
                cells: init("land cells", bytemuck::cast_slice(&layers.cells), storage, d),
                version,
                moisture: (
                    init("member moisture", bytemuck::cast_slice(land.moisture), storage, d),
                    land.moisture.to_vec(),
                ),
                bed_rows: (
                    init("member bed rows", bytemuck::cast_slice(land.bed_rows), storage, d),
                    land.bed_rows.to_vec(),
                ),
            });
        }
        let lb = self.land.as_mut().expect("just set");
        let p: &LandParams32 = &layers.params;
        self.queue.write_buffer(&lb.uniform, 0, bytemuck::bytes_of(p));
        if lb.moisture.1.as_slice() != land.moisture {
            let buf = init("member moisture", bytemuck::cast_slice(land.moisture), storage, &self.device);
            lb.moisture = (buf, land.moisture.to_vec());
        }
        if lb.bed_rows.1.as_slice() != land.bed_rows {
            let buf = init("member bed rows", bytemuck::cast_slice(land.bed_rows), storage, &self.device);
            lb.bed_rows = (buf, land.bed_rows.to_vec());
        }
        Ok(())
    }

    /// Run the kernel `repeats` times over the batch and read the moved positions into `out`.
    fn step(
        &mut self,
        input: &KernelInput,
        land: Option<&LandInput>,
        out: &mut Vec<[f32; 2]>,
        repeats: u32,
    ) -> Result<KernelCost> {
        let KernelInput { batch, members, params, grid, noise } = *input;
        let mut cost = KernelCost { from_timestamps: self.timestamps.is_some(), ..Default::default() };
        let t = Instant::now();
        self.upload_shared(members, grid, noise);
        if let Some(l) = land {
            self.upload_land(l)?;
        }
        cost.upload_s += t.elapsed().as_secs_f64();
        out.resize(batch.vertices(), [0.0; 2]);
        // Chunks of whole members that fit one binding.
        let mut m0 = 0usize;
        let nm = batch.members();
        while m0 < nm {
            let v0 = batch.offsets[m0] as usize;
            let mut m1 = m0 + 1;
            while m1 < nm && batch.offsets[m1 + 1] as usize - v0 <= self.max_chunk_vertices {
                m1 += 1;
            }
            let v1 = batch.offsets[m1] as usize;
            self.chunk(batch, (m0, m1), (v0, v1), params, land.is_some(), &mut out[v0..v1], repeats, &mut cost)?;
            m0 = m1;
        }
        Ok(cost)
    }

    // Long by design: one dispatch's buffer copies, bind group, pass and read-back, in submission order.
    #[allow(clippy::too_many_arguments)]
    fn chunk(
        &mut self,
        batch: &Batch,
        (m0, m1): (usize, usize),
        (v0, v1): (usize, usize),
        params: &StepParams32,
        land_mode: bool,
        out: &mut [[f32; 2]],
        repeats: u32,
        cost: &mut KernelCost,
    ) -> Result<()> {
        let n = v1 - v0;
        if n == 0 {
            return Ok(());
        }
        self.ensure_vertex_capacity(n);
        let need = 4 * (m1 - m0 + 1) as u64;
        if self.offsets.as_ref().is_none_or(|b| b.size() < need) {
            self.offsets = Some(self.storage("member_offsets", need + need / 2, wgpu::BufferUsages::COPY_DST));
        }
        let wg = (n as u32).div_ceil(WORKGROUP);
        let wx = wg.min(self.max_workgroups);
        let wy = wg.div_ceil(wx);
        let mut p = *params;
        p.vertex_count = n as u32;
        p.row_stride = wx * WORKGROUP;
        p.member_base = batch.member_base + m0 as u32;

        // 1. upload
        let t = Instant::now();
        {
            let vb = self.vertex.as_ref().expect("allocated");
            self.queue.write_buffer(&vb.pos, 0, bytemuck::cast_slice(&batch.pos[v0..v1]));
            // the chunk's members' offsets, relative to its first vertex
            let shifted: Vec<u32> = batch.offsets[m0..=m1].iter().map(|o| o - v0 as u32).collect();
            self.queue.write_buffer(self.offsets.as_ref().expect("allocated"), 0, bytemuck::cast_slice(&shifted));
            self.queue.write_buffer(&vb.member, 0, bytemuck::cast_slice(&batch.vertex_member[v0..v1]));
            self.queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&p));
            self.queue.submit(None);
        }
        self.wait()?;
        cost.upload_s += t.elapsed().as_secs_f64();

        // 2. kernel
        let t = Instant::now();
        let vb = self.vertex.as_ref().expect("allocated");
        fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }
        }
        let mut entries = vec![
            entry(0, &self.uniform),
            entry(1, &vb.pos),
            entry(2, self.offsets.as_ref().expect("allocated")),
            entry(3, &vb.member),
            entry(4, &self.members.as_ref().expect("uploaded").0),
            entry(5, &self.field.as_ref().expect("uploaded").0),
            entry(6, &self.noise.as_ref().expect("uploaded").0),
            entry(7, &vb.out),
        ];
        let (pipeline, layout) = match (land_mode, self.land.as_ref(), self.land_pipeline.as_ref()) {
            (false, _, _) => (&self.pipeline, &self.layout),
            (true, Some(lb), Some((p, l))) => {
                entries.extend([
                    entry(8, &lb.uniform),
                    entry(9, &lb.fuel_table),
                    entry(10, &lb.cells),
                    entry(11, &lb.moisture.0),
                    entry(12, &lb.bed_rows.0),
                ]);
                (p, l)
            }
            (true, _, _) => return Err(Error::Runtime("GPU landscape step before its buffers were uploaded".into())),
        };
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("huygens"),
            layout,
            entries: &entries,
        });
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("huygens") });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("huygens"),
                timestamp_writes: self.timestamps.as_ref().map(|ts| wgpu::ComputePassTimestampWrites {
                    query_set: &ts.set,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }),
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind, &[]);
            for _ in 0..repeats {
                pass.dispatch_workgroups(wx, wy, 1);
            }
        }
        if let Some(ts) = &self.timestamps {
            enc.resolve_query_set(&ts.set, 0..2, &ts.resolve, 0);
            enc.copy_buffer_to_buffer(&ts.resolve, 0, &ts.readback, 0, 16);
        }
        self.queue.submit(Some(enc.finish()));
        self.wait()?;
        let wall = t.elapsed().as_secs_f64();
        cost.kernel_s += match &self.timestamps {
            Some(ts) => {
                let raw = self.map_read(&ts.readback, 16)?;
                let stamps: &[u64] = bytemuck::cast_slice(&raw);
                let dt = stamps[1].wrapping_sub(stamps[0]) as f64 * ts.period_ns * 1e-9;
                if dt > 0.0 && dt < 10.0 * wall + 1.0 {
                    dt
                } else {
                    wall
                }
            }
            None => wall,
        };

        // 3. download
        let t = Instant::now();
        let bytes = 8 * n as u64;
        let mut enc = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("download") });
        enc.copy_buffer_to_buffer(&vb.out, 0, &vb.readback, 0, bytes);
        self.queue.submit(Some(enc.finish()));
        let raw = self.map_read(&vb.readback, bytes)?;
        out.copy_from_slice(bytemuck::cast_slice(&raw));
        cost.download_s += t.elapsed().as_secs_f64();
        Ok(())
    }

    /// Map `buffer[0..bytes]`, copy it out, unmap.
    fn map_read(&self, buffer: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>> {
        let slice = buffer.slice(0..bytes);
        let done = Arc::new(Mutex::new(None));
        let d = done.clone();
        slice.map_async(wgpu::MapMode::Read, move |r| *d.lock().unwrap_or_else(|p| p.into_inner()) = Some(r));
        self.wait()?;
        match done.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(Ok(())) => {}
            Some(Err(e)) => return Err(Error::Runtime(format!("GPU readback failed: {e}"))),
            None => return Err(Error::Runtime("GPU readback did not complete".into())),
        }
        let v = {
            let view = slice.get_mapped_range().map_err(|e| Error::Runtime(format!("GPU readback: {e}")))?;
            view.to_vec()
        };
        buffer.unmap();
        Ok(v)
    }
}

impl HuygensKernel for GpuKernel {
    fn run(&mut self, input: &KernelInput, out: &mut Vec<[f32; 2]>, repeats: u32) -> Result<KernelCost> {
        self.step(input, None, out, repeats)
    }
}

impl LandscapeKernel for GpuKernel {
    fn run_landscape(
        &mut self,
        input: &KernelInput,
        land: &LandInput,
        out: &mut Vec<[f32; 2]>,
        repeats: u32,
    ) -> Result<KernelCost> {
        self.step(input, Some(land), out, repeats)
    }
}
