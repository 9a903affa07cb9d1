//! Stepping an ensemble: the Huygens kernel on the chosen backend over all vertices of all
//! members at once, then the topology work (clipping, rediscretisation) on the CPU, rayon over
//! members. Timings are kept per phase.

use crate::ensemble::kernel::land::{LandInput, LandscapeLayers, MemberMoisture32};
use crate::ensemble::kernel::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use crate::ensemble::kernel::{Backend, HuygensKernel, KernelCost, KernelInput, LandscapeKernel};
use crate::error::{Error, Result};
use crate::fire::front::finish_step;
use crate::fire::StepParams;
use crate::math::{pt, Point};
use rayon::prelude::*;
use serde::Serialize;
use std::borrow::Cow;
use std::time::Instant;

/// Memory a member's ring vertex costs while the ensemble steps, B: the f32 ring, the packed
/// kernel input and output, and the f64 working copies of a topology group, counted
/// generously.
pub const MEMBER_VERTEX_BYTES: f64 = 128.0;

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
    /// Wall time of the pipelined GPU steps, in which kernel, transfers and topology overlap
    /// (so the phases above sum to more than this).
    pub overlapped_wall_s: f64,
}

impl std::ops::AddAssign<KernelCost> for Timings {
    fn add_assign(&mut self, cost: KernelCost) {
        self.kernel_s += cost.kernel_s;
        self.upload_s += cost.upload_s;
        self.download_s += cost.download_s;
        self.kernel_from_timestamps = cost.from_timestamps;
    }
}

impl Timings {
    /// Sum of the phases.
    pub fn total_s(&self) -> f64 {
        self.kernel_s + self.upload_s + self.download_s + self.topology_s + self.pack_s + self.fields_s
    }
}

/// A contiguous range of members packed into one batch (the GPU backend overlaps the kernel of
/// one group with the topology work of the previous one).
#[derive(Debug, Clone, Default)]
struct Group {
    members: std::ops::Range<usize>,
    batch: Batch,
    moved: Vec<[f32; 2]>,
}

/// The kernel's landscape mode (`huygens_landscape`): the layers in the ensemble's local frame,
/// their version (bump it when they change, so a GPU backend re-uploads them) and every member's
/// fuel moistures.
#[derive(Debug, Clone)]
pub struct EnsembleLand {
    pub layers: LandscapeLayers,
    pub version: u64,
    /// `layers.moisture_groups()` sets per member, member-major.
    pub moisture: Vec<MemberMoisture32>,
    /// With `layers.params.fuel_swaps`: each member's bed row for every fuel-table row,
    /// member-major (`ensemble::fuel_swap`); empty otherwise.
    pub bed_rows: Vec<u32>,
}

/// What the kernel reads per ring: its member's perturbation, noise lattice and moistures.
struct RingInputs<'a> {
    members: Cow<'a, [Member32]>,
    noise: Option<Cow<'a, NoiseLattice>>,
    moisture: Option<Cow<'a, [MemberMoisture32]>>,
    bed_rows: Cow<'a, [u32]>,
}

/// Groups a GPU step is split into, so that the CPU clips group g − 1 while the GPU moves g.
const PIPELINE_GROUPS: usize = 4;

/// A batch of members, each a CCW ring (or, with several fires, a few), stepped together.
#[derive(Debug, Clone)]
pub struct Ensemble {
    /// Absolute position (m) of the local origin of the f32 frame.
    pub origin: Point,
    /// The rings the kernel moves, local frame, f32: each member's one ring, member by member;
    /// or, for an ensemble of several fires ([`Ensemble::with_more_fires`]), each member's rings
    /// one after another ([`Ensemble::member_of_ring`]).
    pub rings: Vec<Vec<[f32; 2]>>,
    /// With several fires: the member of every ring (non-decreasing). Empty: ring k is member
    /// k's only one (every ensemble of one fire, whose code paths stay as they were).
    ring_member: Vec<u32>,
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
    /// With a landscape, the kernel's landscape mode: Rothermel surface fire per vertex, the
    /// grid's wind; without, the paper's fields.
    pub land: Option<EnsembleLand>,
    groups: Vec<Group>,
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
            land: None,
            groups: Vec::new(),
            ring_member: Vec::new(),
        }
    }

    /// The same ensemble with more fires: every member also starts from each ring of `more`
    /// (absolute m, made CCW). The fires of a member spread apart until they touch, and merge
    /// then (see [`Ensemble::step`]).
    pub fn with_more_fires(mut self, more: &[Vec<Point>]) -> Self {
        if more.is_empty() {
            return self;
        }
        let o = self.origin;
        let local: Vec<Vec<[f32; 2]>> = more
            .iter()
            .map(|r| {
                let mut r = r.clone();
                crate::geometry::make_ccw(&mut r);
                r.iter().map(|p| [(p.x - o.x) as f32, (p.y - o.y) as f32]).collect()
            })
            .collect();
        let members = self.members.len();
        let first = std::mem::take(&mut self.rings);
        for (m, ring) in first.into_iter().enumerate().take(members) {
            self.rings.push(ring);
            self.ring_member.push(m as u32);
            for r in &local {
                self.rings.push(r.clone());
                self.ring_member.push(m as u32);
            }
        }
        self
    }

    /// Whether a member may have several rings (an ensemble of several fires).
    pub fn has_several_fires(&self) -> bool {
        !self.ring_member.is_empty()
    }

    /// The member ring `k` belongs to.
    pub fn member_of_ring(&self, k: usize) -> usize {
        self.ring_member.get(k).map_or(k, |&m| m as usize)
    }

    /// Each member's rings in absolute metres (one each for an ensemble of one fire).
    pub fn member_rings_abs(&self) -> Vec<Vec<Vec<Point>>> {
        let mut out: Vec<Vec<Vec<Point>>> = vec![Vec::new(); self.members.len()];
        for k in 0..self.rings.len() {
            if let Some(rings) = out.get_mut(self.member_of_ring(k)) {
                rings.push(self.ring_abs(k));
            }
        }
        out
    }

    /// Replace the fronts of the members `fronts` names (member, its fires' rings, absolute m;
    /// each made CCW): an observation's correction. A member may gain or lose fires; while every
    /// member has one ring the ensemble stays one of one fire.
    pub fn set_member_fronts(&mut self, fronts: Vec<(usize, Vec<Vec<Point>>)>) {
        let o = self.origin;
        let local = |r: &[Point]| -> Vec<[f32; 2]> {
            let mut r = r.to_vec();
            crate::geometry::make_ccw(&mut r);
            r.iter().map(|q| [(q.x - o.x) as f32, (q.y - o.y) as f32]).collect()
        };
        let n = self.members.len();
        let mut per_member: Vec<Vec<Vec<[f32; 2]>>> = vec![Vec::new(); n];
        for (k, ring) in std::mem::take(&mut self.rings).into_iter().enumerate() {
            let m = self.member_of_ring(k);
            if m < n {
                per_member[m].push(ring);
            }
        }
        for (m, rings) in fronts {
            if m < n && !rings.is_empty() {
                per_member[m] = rings.iter().map(|r| local(r)).collect();
            }
        }
        let one_each = per_member.iter().all(|r| r.len() == 1);
        self.ring_member.clear();
        for (m, rings) in per_member.into_iter().enumerate() {
            for r in rings {
                self.rings.push(r);
                if !one_each {
                    self.ring_member.push(m as u32);
                }
            }
        }
    }

    /// The kernel's per-ring inputs: each ring's member's perturbation, noise lattice and fuel
    /// moistures (the ensemble's own, borrowed, when every member has one ring).
    fn ring_inputs_of<'a>(
        members: &'a [Member32],
        noise: Option<&'a NoiseLattice>,
        land: Option<&'a EnsembleLand>,
        ring_member: &[u32],
    ) -> RingInputs<'a> {
        if ring_member.is_empty() {
            return RingInputs {
                members: Cow::Borrowed(members),
                noise: noise.map(Cow::Borrowed),
                moisture: land.map(|l| Cow::Borrowed(l.moisture.as_slice())),
                bed_rows: Cow::Borrowed(land.map_or(&[][..], |l| l.bed_rows.as_slice())),
            };
        }
        let of = |k: usize| ring_member[k] as usize;
        let rings = ring_member.len();
        let per_member = members;
        let members = (0..rings).map(|k| per_member[of(k)]).collect::<Vec<_>>();
        let noise = noise.map(|n| {
            let block = n.factors.len() / per_member.len().max(1);
            let mut factors = Vec::with_capacity(block * rings);
            for k in 0..rings {
                factors.extend_from_slice(&n.factors[of(k) * block..(of(k) + 1) * block]);
            }
            Cow::Owned(NoiseLattice {
                nx: n.nx,
                ny: n.ny,
                x0_m: n.x0_m,
                y0_m: n.y0_m,
                spacing_m: n.spacing_m,
                channels: n.channels,
                factors,
            })
        });
        let moisture = land.map(|l| {
            let g = l.layers.moisture_groups();
            Cow::Owned((0..rings).flat_map(|k| l.moisture[of(k) * g..(of(k) + 1) * g].iter().copied()).collect())
        });
        let bed_rows = match land.filter(|l| !l.bed_rows.is_empty()) {
            Some(l) => {
                let rows = l.layers.fuel_table.len();
                Cow::Owned(
                    (0..rings).flat_map(|k| l.bed_rows[of(k) * rows..(of(k) + 1) * rows].iter().copied()).collect(),
                )
            }
            None => Cow::Borrowed(&[][..]),
        };
        RingInputs { members: Cow::Owned(members), noise, moisture, bed_rows }
    }

    /// Join the fires of each member that now overlap (the union of their rings; pockets they
    /// close burn at once, as a single ring's do), and drop rings that loop clipping emptied.
    fn merge_touching_fires(&mut self) {
        if self.ring_member.is_empty() {
            return;
        }
        let o = self.origin;
        let mut spans: Vec<std::ops::Range<usize>> = Vec::new();
        for k in 0..self.rings.len() {
            match spans.last_mut() {
                Some(s) if self.ring_member[s.start] == self.ring_member[k] => s.end = k + 1,
                _ => spans.push(k..k + 1),
            }
        }
        let rings = &self.rings;
        let merged: Vec<Option<Vec<Vec<[f32; 2]>>>> = spans
            .par_iter()
            .map(|span| {
                if span.len() < 2 {
                    return None;
                }
                let abs: Vec<Vec<Point>> = rings[span.clone()]
                    .iter()
                    .map(|r| r.iter().map(|q| pt(o.x + q[0] as f64, o.y + q[1] as f64)).collect())
                    .collect();
                let n = abs.len();
                let touch = (0..n).any(|i| (i + 1..n).any(|j| crate::geometry::rings_touch(&abs[i], &abs[j])));
                if !touch {
                    return None;
                }
                let refs: Vec<&[Point]> = abs.iter().map(Vec::as_slice).collect();
                let region = crate::geometry::boolean::positive_region(&refs);
                let outers: Vec<Vec<[f32; 2]>> = region
                    .into_iter()
                    .filter_map(|shape| shape.into_iter().next())
                    .filter(|outer| outer.len() >= 3)
                    .map(|outer| outer.iter().map(|p| [(p.x - o.x) as f32, (p.y - o.y) as f32]).collect())
                    .collect();
                // (a union that came out empty keeps the rings it had)
                (!outers.is_empty()).then_some(outers)
            })
            .collect();
        if merged.iter().all(Option::is_none) {
            return;
        }
        let (mut rings, mut owner) = (Vec::with_capacity(self.rings.len()), Vec::with_capacity(self.rings.len()));
        let old = std::mem::take(&mut self.rings);
        let mut old = old.into_iter();
        for (span, new) in spans.iter().zip(merged) {
            let m = self.ring_member[span.start];
            let kept: Vec<Vec<[f32; 2]>> = old.by_ref().take(span.len()).collect();
            for r in new.unwrap_or(kept) {
                rings.push(r);
                owner.push(m);
            }
        }
        self.rings = rings;
        // every member down to one ring: an ensemble of one fire again (no per-ring copies)
        let one_each = owner.len() == self.members.len() && owner.iter().enumerate().all(|(k, &m)| m as usize == k);
        self.ring_member = if one_each { Vec::new() } else { owner };
    }

    /// Replace the input grid.
    pub fn set_grid(&mut self, grid: FieldGrid) {
        if grid != self.grid {
            self.grid = grid;
            self.grid_version += 1;
        }
    }

    /// Mark the input grid as changed in place (see [`crate::ensemble::fields::resample_window`]).
    pub fn grid_changed(&mut self) {
        self.grid_version += 1;
    }

    /// Bounding box of all members' rings, absolute m.
    pub fn bbox_abs(&self) -> Option<(Point, Point)> {
        let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
        for q in self.rings.iter().flatten() {
            lo = [lo[0].min(q[0]), lo[1].min(q[1])];
            hi = [hi[0].max(q[0]), hi[1].max(q[1])];
        }
        (lo[0] <= hi[0]).then(|| {
            let o = self.origin;
            (pt(o.x + lo[0] as f64, o.y + lo[1] as f64), pt(o.x + hi[0] as f64, o.y + hi[1] as f64))
        })
    }

    /// The uniform parameters of the kernel (vertex count, row stride and member base are set
    /// per dispatch by the backend).
    pub fn kernel_params(&self) -> StepParams32 {
        let n = self.noise.as_ref();
        StepParams32 {
            vertex_count: 0,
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
            noise_on: n.map_or(0, |n| n.channels.min(3)),
            row_stride: 0,
            member_base: 0,
        }
    }

    /// Split the members into `g` contiguous groups (empty groups dropped).
    fn regroup(&mut self, g: usize) {
        let m = self.rings.len();
        let g = g.clamp(1, m.max(1));
        if self.groups.len() == g && self.groups.last().is_some_and(|l| l.members.end == m) {
            return;
        }
        self.groups = (0..g)
            .map(|k| Group { members: k * m / g..(k + 1) * m / g, ..Default::default() })
            .filter(|gr| !gr.members.is_empty())
            .collect();
    }

    fn pack_group(rings: &[Vec<[f32; 2]>], gr: &mut Group) {
        gr.batch.repack(&rings[gr.members.clone()], gr.members.start as u32);
    }

    /// Pack all rings into the batches (one group).
    pub fn pack(&mut self) {
        let t = Instant::now();
        self.regroup(1);
        let rings = &self.rings;
        for gr in &mut self.groups {
            Self::pack_group(rings, gr);
        }
        self.timings.pack_s += t.elapsed().as_secs_f64();
    }

    /// Vertices in the packed batches.
    pub fn packed_vertices(&self) -> usize {
        self.groups.iter().map(|g| g.batch.vertices()).sum()
    }

    /// The packed batch of the first group (after [`Self::pack`], the whole ensemble).
    pub fn batch(&self) -> Option<&Batch> {
        self.groups.first().map(|g| &g.batch)
    }

    /// Positions after the last kernel run of the first group (after [`Self::pack`] and
    /// [`Self::run_kernel`], every vertex of [`Self::batch`], in its order).
    pub fn moved(&self) -> Option<&[[f32; 2]]> {
        self.groups.first().map(|g| g.moved.as_slice())
    }

    /// Positions after the last kernel run, per group.
    pub fn moved_len(&self) -> usize {
        self.groups.iter().map(|g| g.moved.len()).sum()
    }

    fn kernel_on(
        backend: &mut Backend,
        gr: &mut Group,
        per_ring: &RingInputs,
        params: &StepParams32,
        grid: (&FieldGrid, u64),
        land: Option<&EnsembleLand>,
        repeats: u32,
    ) -> Result<KernelCost> {
        let noise = per_ring.noise.as_deref();
        let input = KernelInput { batch: &gr.batch, members: &per_ring.members, params, grid, noise };
        match (land, per_ring.moisture.as_deref()) {
            (Some(l), Some(moisture)) => {
                let li = LandInput { layers: (&l.layers, l.version), moisture, bed_rows: &per_ring.bed_rows };
                backend.run_landscape(&input, &li, &mut gr.moved, repeats)
            }
            _ => backend.run(&input, &mut gr.moved, repeats),
        }
    }

    /// Run the kernel `repeats` times on the packed batches (the results land in the groups'
    /// `moved`; the rings are not changed). Benches use repeats > 1 to time the kernel alone.
    pub fn run_kernel(&mut self, backend: &mut Backend, repeats: u32) -> Result<()> {
        let params = self.kernel_params();
        let grid = (&self.grid, self.grid_version);
        let mut total = KernelCost::default();
        let per_ring = Self::ring_inputs_of(&self.members, self.noise.as_ref(), self.land.as_ref(), &self.ring_member);
        for gr in &mut self.groups {
            total += Self::kernel_on(backend, gr, &per_ring, &params, grid, self.land.as_ref(), repeats)?;
        }
        self.timings += total;
        Ok(())
    }

    /// One full step: pack, kernel, topology. On a GPU the members go in groups and the CPU
    /// clips and rediscretises one group while the GPU moves the next (the phase timings then
    /// overlap and sum to more than the wall time).
    pub fn step(&mut self, backend: &mut Backend) -> Result<()> {
        match backend {
            Backend::Cpu => {
                self.pack();
                self.run_kernel(backend, 1)?;
                self.vertex_steps += self.packed_vertices() as u64;
                let t = Instant::now();
                for k in 0..self.groups.len() {
                    self.topology(k)?;
                }
                self.timings.topology_s += t.elapsed().as_secs_f64();
            }
            Backend::Gpu(_) => self.step_pipelined(backend)?,
        }
        if !self.ring_member.is_empty() {
            let t = Instant::now();
            self.merge_touching_fires();
            self.timings.topology_s += t.elapsed().as_secs_f64();
        }
        self.steps_done += 1;
        self.t_min += self.step_params.dt_s / 60.0;
        self.check_growth()
    }

    /// The members' rings grow at run time, so their size cannot be checked before the run:
    /// after each step their vertices, at [`MEMBER_VERTEX_BYTES`] each, must fit the memory
    /// budget (exit 1 naming the count otherwise).
    fn check_growth(&self) -> Result<()> {
        let vertices = self.packed_vertices();
        let (limit, source) = crate::budget::budget();
        let need = vertices as f64 * MEMBER_VERTEX_BYTES;
        if need > limit as f64 {
            return Err(crate::Error::Runtime(format!(
                "the members' perimeters grew to {vertices} vertices at t = {:.1} min; at {MEMBER_VERTEX_BYTES} B \
                 a vertex they need {}, more than the memory budget ({}, {source}): fewer --members, a larger \
                 Ω, a shorter horizon, or --max-memory",
                self.t_min,
                crate::budget::human(need),
                crate::budget::human(limit as f64)
            )));
        }
        Ok(())
    }

    fn step_pipelined(&mut self, backend: &mut Backend) -> Result<()> {
        let wall = Instant::now();
        let g = if self.rings.len() >= 4 * PIPELINE_GROUPS { PIPELINE_GROUPS } else { 1 };
        self.regroup(g);
        let params = self.kernel_params();
        let grid = (&self.grid, self.grid_version);
        let per_ring = Self::ring_inputs_of(&self.members, self.noise.as_ref(), self.land.as_ref(), &self.ring_member);
        let land = self.land.as_ref();
        let (origin, sp) = (self.origin, &self.step_params);
        // the rings of each group, as disjoint mutable slices
        let mut ring_parts: Vec<&mut [Vec<[f32; 2]>]> = Vec::with_capacity(self.groups.len());
        let mut rest = &mut self.rings[..];
        for gr in &self.groups {
            let (a, b) = rest.split_at_mut(gr.members.len());
            ring_parts.push(a);
            rest = b;
        }
        let groups = &mut self.groups;
        let n = groups.len();
        let (mut cost, mut pack_s, mut topo_s, mut vertices) = (KernelCost::default(), 0.0, 0.0, 0u64);
        for k in 0..=n {
            // the GPU moves group k (packed first) while the CPU clips group k − 1
            let (done, todo) = groups.split_at_mut(k);
            let (rings_done, rings_todo) = ring_parts.split_at_mut(k);
            let (gpu_side, cpu_side) = rayon::join(
                || -> Result<Option<(KernelCost, f64, usize)>> {
                    let (Some(gr), Some(rings)) = (todo.first_mut(), rings_todo.first()) else { return Ok(None) };
                    let t = Instant::now();
                    gr.batch.repack(rings, gr.members.start as u32);
                    let pack = t.elapsed().as_secs_f64();
                    let c = Self::kernel_on(backend, gr, &per_ring, &params, grid, land, 1)?;
                    Ok(Some((c, pack, gr.batch.vertices())))
                },
                || -> Result<f64> {
                    let (Some(gr), Some(rings)) = (done.last(), rings_done.last_mut()) else { return Ok(0.0) };
                    let t = Instant::now();
                    finish_group(origin, sp, gr, rings)?;
                    Ok(t.elapsed().as_secs_f64())
                },
            );
            topo_s += cpu_side?;
            if let Some((c, p, nv)) = gpu_side? {
                cost += c;
                pack_s += p;
                vertices += nv as u64;
            }
        }
        self.timings += cost;
        self.timings.pack_s += pack_s;
        self.timings.topology_s += topo_s;
        self.timings.overlapped_wall_s += wall.elapsed().as_secs_f64();
        self.vertex_steps += vertices;
        Ok(())
    }

    /// Clip and rediscretise the moved rings of group `k` (rayon over its members).
    fn topology(&mut self, k: usize) -> Result<()> {
        let gr = &self.groups[k];
        let range = gr.members.clone();
        finish_group(self.origin, &self.step_params, gr, &mut self.rings[range])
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

/// Clip and rediscretise the moved rings of one group into `rings` (the group's members).
fn finish_group(origin: Point, p: &StepParams, gr: &Group, rings: &mut [Vec<[f32; 2]>]) -> Result<()> {
    if gr.moved.len() != gr.batch.vertices() {
        return Err(Error::Runtime(format!(
            "ensemble: kernel returned {} positions for {} vertices",
            gr.moved.len(),
            gr.batch.vertices()
        )));
    }
    let o = origin;
    rings.par_iter_mut().enumerate().for_each(|(k, ring)| {
        let r = gr.batch.member_range(k);
        let abs: Vec<Point> = gr.moved[r].iter().map(|q| pt(o.x + q[0] as f64, o.y + q[1] as f64)).collect();
        let to_abs = |q: &[f32; 2]| pt(o.x + q[0] as f64, o.y + q[1] as f64);
        let n = ring.len();
        // signed area of the previous front in absolute coordinates, as `signed_area` computes it
        let area = || {
            if n < 3 {
                return 0.0;
            }
            let o0 = to_abs(&ring[0]);
            let mut s = 0.0;
            for i in 1..n - 1 {
                let (a, b) = (to_abs(&ring[i]) - o0, to_abs(&ring[i + 1]) - o0);
                s += a.x * b.y - a.y * b.x;
            }
            0.5 * s
        };
        let prev = || Cow::Owned(ring.iter().map(to_abs).collect::<Vec<Point>>());
        if let Some(next) = finish_step(n, area, prev, abs, p) {
            ring.clear();
            ring.extend(next.iter().map(|q| [(q.x - o.x) as f32, (q.y - o.y) as f32]));
        }
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ring::regular_polygon;
    use crate::geometry::RediscretiseParams;

    /// Two members, each with two fires 300 m apart in a calm 10 m/min spread: the fires burn
    /// apart (two rings each, every ring stepped with its member's perturbation), then merge into
    /// one ring per member when they meet; a member's fires and the members stay in order.
    #[test]
    fn a_members_fires_burn_apart_then_merge() {
        let step = StepParams {
            dt_s: 30.0,
            lb_max: 8.0,
            rediscretise: RediscretiseParams { omega_m: 10.0, merge_fraction: 0.1 },
            domain_m: 4000.0,
        };
        let (a, b) = (pt(1850.0, 2000.0), pt(2150.0, 2000.0));
        let grid = FieldGrid::uniform(10.0, 0.0, 0.0);
        let slow = Member32 { ros_factor: 0.5, ..Member32::IDENTITY };
        let mut ens = Ensemble::new(
            &regular_polygon(a, 20.0, 16),
            0.0,
            pt(2000.0, 2000.0),
            vec![Member32::IDENTITY, slow],
            None,
            grid,
            step,
        )
        .with_more_fires(&[regular_polygon(b, 20.0, 16)]);
        assert!(ens.has_several_fires());
        assert_eq!((ens.rings.len(), ens.member_of_ring(1), ens.member_of_ring(2)), (4, 0, 1));
        let mut backend = Backend::Cpu;
        let radius = |ring: &[Point], c: Point| ring.iter().map(|q| (q - c).norm()).sum::<f64>() / ring.len() as f64;
        for _ in 0..10 {
            ens.step(&mut backend).unwrap();
        }
        // 5 min: 20 m + 50 m (member 0) and 20 m + 25 m (member 1), apart
        let fronts = ens.member_rings_abs();
        assert_eq!(fronts.iter().map(Vec::len).collect::<Vec<_>>(), vec![2, 2]);
        assert!((radius(&fronts[0][0], a) - 70.0).abs() < 3.0, "{}", radius(&fronts[0][0], a));
        assert!((radius(&fronts[1][1], b) - 45.0).abs() < 3.0, "{}", radius(&fronts[1][1], b));
        for _ in 0..20 {
            ens.step(&mut backend).unwrap();
        }
        // 15 min: member 0's fires (170 m each) have met and merged; member 1's (95 m) not yet
        let fronts = ens.member_rings_abs();
        assert_eq!(fronts.iter().map(Vec::len).collect::<Vec<_>>(), vec![1, 2]);
        assert!(ens.has_several_fires());
        let merged = &fronts[0][0];
        assert!(crate::geometry::is_simple(merged) && crate::geometry::is_ccw(merged));
        let area = crate::geometry::area(merged);
        let disc = std::f64::consts::PI * 170.0f64.powi(2);
        assert!(area > 1.5 * disc && area < 2.0 * disc, "the union of two overlapping discs: {area} m²");
        assert!(crate::geometry::contains_point(merged, pt(2000.0, 2000.0)), "the ground between them burned");
        // 30 min: member 1's (170 m) too: one ring each, an ensemble of one fire again
        for _ in 0..30 {
            ens.step(&mut backend).unwrap();
        }
        assert_eq!(ens.member_rings_abs().iter().map(Vec::len).collect::<Vec<_>>(), vec![1, 1]);
        assert!(!ens.has_several_fires());
    }
}
