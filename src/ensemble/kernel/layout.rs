//! The ensemble as the GPU sees it: struct of arrays over all vertices of all members, member
//! offsets and neighbour indices, and the `#[repr(C)]` mirrors of the WGSL structs in
//! `huygens.wgsl` (tests check that sizes and offsets agree with naga's layout).
//!
//! Positions are `f32` metres relative to the ensemble's local origin (WGSL has no `f64`; near
//! the origin f32 resolves millimetres over tens of kilometres).

use bytemuck::{Pod, Zeroable};

/// Mirror of WGSL `Params` (uniform buffer, 64 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct StepParams32 {
    /// Vertices in this dispatch.
    pub vertex_count: u32,
    /// Δt, minutes.
    pub dt_min: f32,
    /// Cap on the length-to-breadth ratio.
    pub lb_max: f32,
    pub field_nx: u32,
    pub field_ny: u32,
    /// South-west corner of the input grid relative to the local origin, m.
    pub field_x0_m: f32,
    pub field_y0_m: f32,
    pub field_cell_m: f32,
    pub noise_nx: u32,
    pub noise_ny: u32,
    pub noise_x0_m: f32,
    pub noise_y0_m: f32,
    pub noise_spacing_m: f32,
    /// Channels of the noise lattice (0: no lattice; 1: R factor; 2: also a direction offset;
    /// 3: also a wind-speed factor).
    pub noise_on: u32,
    /// Invocations per row of a 2-D dispatch (workgroups in x × 256).
    pub row_stride: u32,
    /// Global index of the first member of the batch (offsets are indexed from it).
    pub member_base: u32,
}

/// Mirror of WGSL `Member`: one member's perturbation (16 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Member32 {
    /// Multiplier of R.
    pub ros_factor: f32,
    /// Added to U, m/s (U is floored at 0).
    pub wind_speed_add_m_per_s: f32,
    /// sin and cos of the wind-direction offset (radians, clockwise).
    pub dir_sin: f32,
    pub dir_cos: f32,
}

impl Member32 {
    /// The unperturbed member.
    pub const IDENTITY: Member32 =
        Member32 { ros_factor: 1.0, wind_speed_add_m_per_s: 0.0, dir_sin: 0.0, dir_cos: 1.0 };
}

/// Input grid: cell `iy * nx + ix` holds (R m/min, U m/s, sin θ, cos θ), θ toward, clockwise
/// from north. Nearest-cell lookup; outside the grid the nearest edge cell.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldGrid {
    pub nx: u32,
    pub ny: u32,
    /// South-west corner relative to the local origin, m.
    pub x0_m: f32,
    pub y0_m: f32,
    pub cell_m: f32,
    pub cells: Vec<[f32; 4]>,
}

impl FieldGrid {
    /// A one-cell grid with homogeneous inputs.
    pub fn uniform(ros_m_per_min: f32, wind_speed_m_per_s: f32, wind_toward_rad: f32) -> Self {
        let (s, c) = wind_toward_rad.sin_cos();
        Self { nx: 1, ny: 1, x0_m: 0.0, y0_m: 0.0, cell_m: 1.0, cells: vec![[ros_m_per_min, wind_speed_m_per_s, s, c]] }
    }
}

/// Per-member R factors at the nodes of a coarse lattice (spatially correlated noise).
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseLattice {
    /// At least 2 × 2 nodes.
    pub nx: u32,
    pub ny: u32,
    pub x0_m: f32,
    pub y0_m: f32,
    pub spacing_m: f32,
    /// Values per node: 1 (the R factor), 2 (the R factor, then a wind-direction offset in
    /// radians, added to θ: the assimilating ensemble's local direction error) or 3 (those, then
    /// a wind-speed factor multiplying U before the member's offset is added: its local speed
    /// error).
    pub channels: u32,
    /// `members × nx × ny × channels`, member-major, row = y, channels innermost.
    pub factors: Vec<f32>,
}

/// All vertices of all members, struct of arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Batch {
    /// Position of every vertex, m, local frame.
    pub pos: Vec<[f32; 2]>,
    /// Member of every vertex (global index: `member_base` + position in the batch).
    pub vertex_member: Vec<u32>,
    /// Global index of the batch's first member.
    pub member_base: u32,
    /// Member `member_base + k` owns vertices `offsets[k]..offsets[k + 1]`, one CCW ring; the neighbour indices
    /// of a vertex follow from them ([`Batch::neighbours`]), so they need not be stored or sent.
    pub offsets: Vec<u32>,
}

impl Batch {
    /// Pack rings (one per member, CCW, local frame) into a batch.
    pub fn from_rings(rings: &[Vec<[f32; 2]>]) -> Self {
        let mut b = Batch::default();
        b.repack(rings, 0);
        b
    }

    /// Refill from rings, reusing the allocations.
    pub fn repack(&mut self, rings: &[Vec<[f32; 2]>], member_base: u32) {
        use rayon::prelude::*;
        self.member_base = member_base;
        self.offsets.clear();
        self.offsets.push(0);
        let mut total = 0usize;
        for r in rings {
            total += r.len();
            self.offsets.push(total as u32);
        }
        self.pos.resize(total, [0.0; 2]);
        self.vertex_member.resize(total, 0);
        // Split the flat arrays at member boundaries and fill members in parallel.
        let mut parts = Vec::with_capacity(rings.len());
        let (mut pos, mut mem) = (&mut self.pos[..], &mut self.vertex_member[..]);
        for r in rings {
            let n = r.len();
            let (p0, p1) = pos.split_at_mut(n);
            let (m0, m1) = mem.split_at_mut(n);
            parts.push((p0, m0));
            pos = p1;
            mem = m1;
        }
        parts.into_par_iter().zip(rings.par_iter()).enumerate().with_min_len(8).for_each(|(m, ((p, mm), ring))| {
            p.copy_from_slice(ring);
            mm.fill(member_base + m as u32);
        });
    }

    /// (prev, next) neighbour indices of vertex `v` of the batch's `k`-th member, as the shader
    /// computes them.
    #[inline]
    pub fn neighbours(offsets: &[u32], k: u32, v: u32) -> [u32; 2] {
        let first = offsets[k as usize];
        let end = offsets[k as usize + 1];
        let prev = if v == first { end - 1 } else { v - 1 };
        let next = if v + 1 == end { first } else { v + 1 };
        [prev, next]
    }

    /// Number of members.
    pub fn members(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Total vertices.
    pub fn vertices(&self) -> usize {
        self.pos.len()
    }

    /// Vertices of the batch's `k`-th member.
    pub fn member_range(&self, k: usize) -> std::ops::Range<usize> {
        self.offsets[k] as usize..self.offsets[k + 1] as usize
    }
}
