//! GPU-vs-CPU verification on random inputs, shared by the tests and by `firefront bench
//! --verify` (so a machine with a GPU but no toolchain can run the check from the binary).

use super::cpu::huygens_step;
use super::gpu::GpuKernel;
use super::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use super::{HuygensKernel, KernelInput};
use crate::ensemble::rng::CounterRng;
use serde::Serialize;

/// A random ensemble (seeded): members with wobbly rings, random perturbations, a random field grid.
pub fn random_case(
    seed: u64,
    members: usize,
    noise_on: bool,
) -> (Batch, Vec<Member32>, StepParams32, FieldGrid, Option<NoiseLattice>) {
    random_case_with(seed, members, noise_on as u32)
}

/// [`random_case`] with `channels` lattice values per node: 0 (no lattice), 1 (R factor), 2
/// (R factor and wind-direction offset) or 3 (those and a wind-speed factor).
pub fn random_case_with(
    seed: u64,
    members: usize,
    channels: u32,
) -> (Batch, Vec<Member32>, StepParams32, FieldGrid, Option<NoiseLattice>) {
    let noise_on = channels > 0;
    let mut r = CounterRng::new(seed, 0, 77);
    let mut rings = Vec::new();
    for _ in 0..members {
        let n = 3 + (r.next_u64() % 300) as usize;
        let c = [(r.uniform() - 0.5) as f32 * 8000.0, (r.uniform() - 0.5) as f32 * 8000.0];
        let rad = 50.0 + 3000.0 * r.uniform();
        let ring: Vec<[f32; 2]> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                let rr = rad * (1.0 + 0.2 * r.normal());
                [c[0] + (rr * a.cos()) as f32, c[1] + (rr * a.sin()) as f32]
            })
            .collect();
        rings.push(ring);
    }
    // a few coincident neighbours (degenerate chords)
    if let Some(ring) = rings.first_mut() {
        if ring.len() > 4 {
            ring[2] = ring[0];
        }
    }
    let batch = Batch::from_rings(&rings);
    let ms: Vec<Member32> = (0..members)
        .map(|_| {
            let d = 0.3 * r.normal();
            Member32 {
                ros_factor: (0.3 * r.normal()).exp() as f32,
                wind_speed_add_m_per_s: r.normal() as f32,
                dir_sin: d.sin() as f32,
                dir_cos: d.cos() as f32,
            }
        })
        .collect();
    let (nx, ny) = (97u32, 83u32);
    let cells: Vec<[f32; 4]> = (0..nx * ny)
        .map(|_| {
            let th = std::f64::consts::TAU * r.uniform();
            let ros = if r.uniform() < 0.05 { 0.0 } else { 120.0 * r.uniform() };
            [ros as f32, (12.0 * r.uniform()) as f32, th.sin() as f32, th.cos() as f32]
        })
        .collect();
    let grid = FieldGrid { nx, ny, x0_m: -4500.0, y0_m: -4000.0, cell_m: 97.0, cells };
    let noise = noise_on.then(|| {
        let (nx, ny) = (9u32, 7u32);
        NoiseLattice {
            nx,
            ny,
            x0_m: -4000.0,
            y0_m: -4000.0,
            spacing_m: 1000.0,
            channels: channels.min(3),
            factors: (0..members as u32 * nx * ny)
                .flat_map(|_| {
                    let f = (0.2 * r.normal()).exp() as f32;
                    let d = if channels >= 2 { (0.3 * r.normal()) as f32 } else { f32::NAN };
                    let u = if channels >= 3 { (0.3 * r.normal()).exp() as f32 } else { f32::NAN };
                    [f, d, u].into_iter().take(channels.clamp(1, 3) as usize).collect::<Vec<f32>>()
                })
                .collect(),
        }
    });
    let n = noise.as_ref();
    let params = StepParams32 {
        vertex_count: batch.vertices() as u32,
        dt_min: 5.0 / 60.0,
        lb_max: 8.0,
        field_nx: nx,
        field_ny: ny,
        field_x0_m: grid.x0_m,
        field_y0_m: grid.y0_m,
        field_cell_m: grid.cell_m,
        noise_nx: n.map_or(2, |n| n.nx),
        noise_ny: n.map_or(2, |n| n.ny),
        noise_x0_m: n.map_or(0.0, |n| n.x0_m),
        noise_y0_m: n.map_or(0.0, |n| n.y0_m),
        noise_spacing_m: n.map_or(1.0, |n| n.spacing_m),
        noise_on: if noise_on { channels.min(3) } else { 0 },
        row_stride: 0,
        member_base: 0,
    };
    (batch, ms, params, grid, noise)
}

/// Compare GPU and CPU displacements: the length of the error vector, less two f32 ULPs of the
/// position (the output is a position, so a hair of difference in the rate can round the final
/// add to the neighbouring float), relative to the displacement's length (floored at 1 mm).
/// Returns (max relative error, bitwise-equal fraction).
pub fn compare(batch: &Batch, cpu: &[[f32; 2]], gpu: &[[f32; 2]]) -> (f64, f64) {
    assert_eq!(cpu.len(), gpu.len());
    let (mut worst, mut same) = (0.0f64, 0usize);
    for v in 0..cpu.len() {
        let q = batch.pos[v];
        if cpu[v] == gpu[v] {
            same += 1;
            continue;
        }
        let dc = [(cpu[v][0] - q[0]) as f64, (cpu[v][1] - q[1]) as f64];
        let dg = [(gpu[v][0] - q[0]) as f64, (gpu[v][1] - q[1]) as f64];
        let ulp = f32::EPSILON as f64 * q[0].abs().max(q[1].abs()).max(1.0) as f64;
        let err = ((dc[0] - dg[0]).hypot(dc[1] - dg[1]) - 2.0 * ulp).max(0.0);
        worst = worst.max(err / dc[0].hypot(dc[1]).max(1e-3));
    }
    (worst, same as f64 / cpu.len() as f64)
}

/// One verification case.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyCase {
    pub seed: u64,
    pub members: usize,
    pub vertices: usize,
    pub noise: bool,
    /// The kernel's landscape mode (`huygens_landscape`) rather than the paper's fields.
    pub landscape: bool,
    /// Largest |GPU − CPU| displacement error relative to the displacement.
    pub max_rel_error: f64,
    /// Fraction of vertices where the two backends agree bit for bit.
    pub bitwise_equal: f64,
    /// Chunked dispatch (many small chunks) gave exactly the unchunked result.
    pub chunked_equal: bool,
}

/// Relative tolerance of the GPU-vs-CPU comparison: f32 with the WGSL spec's 2.5 ULP division
/// and sqrt, implementation-defined `exp`, and FMA contraction allowed.
pub const REL_TOLERANCE: f64 = 1e-3;

/// Run the GPU kernel against its CPU mirror on random batches.
pub fn verify_gpu(k: &mut GpuKernel) -> crate::error::Result<Vec<VerifyCase>> {
    let mut out = Vec::new();
    // (seed, members, lattice channels): none, the R factor, and the assimilating ensemble's three
    for (seed, members, channels) in [(1u64, 40usize, 0u32), (2, 123, 1), (3, 1, 1), (4, 2000, 1), (5, 300, 3)] {
        let noise_on = channels > 0;
        let (batch, ms, params, grid, noise) = random_case_with(seed, members, channels);
        let mut cpu = Vec::new();
        huygens_step(&batch, &ms, &params, &grid, noise.as_ref(), &mut cpu);
        let mut gpu = Vec::new();
        let input =
            KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, seed), noise: noise.as_ref() };
        k.run(&input, &mut gpu, 1)?;
        let (max_rel_error, bitwise_equal) = compare(&batch, &cpu, &gpu);
        let saved = k.max_chunk_vertices();
        k.set_max_chunk_vertices(997);
        let mut chunked = Vec::new();
        let r = k.run(&input, &mut chunked, 1);
        k.set_max_chunk_vertices(saved);
        r?;
        out.push(VerifyCase {
            seed,
            members,
            vertices: batch.vertices(),
            noise: noise_on,
            landscape: false,
            max_rel_error,
            bitwise_equal,
            chunked_equal: chunked == gpu,
        });
    }
    // the landscape mode: Rothermel per vertex (pow, exp of the GPU's own precision); seed 36
    // with the members' local factors on the moistures (`LandParams.local_moisture`), seed 37
    // with fuel swaps (`ensemble::fuel_swap`, half the models a neighbour)
    let cases = [(31u64, 40usize, 0u32), (32, 123, 1), (34, 300, 2), (35, 200, 3), (36, 200, 3), (37, 150, 3)];
    for (seed, members, channels) in cases {
        let mut c = random_landscape_case(seed, members, channels);
        c.layers.params.local_moisture = (seed == 36) as u32;
        let mut bed_rows = Vec::new();
        if seed == 37 {
            use crate::ensemble::fuel_swap;
            let missing = fuel_swap::missing_codes(&c.layers.fuel_codes, &[]);
            c.layers = c.layers.clone().with_fuel_swaps(&missing);
            bed_rows = fuel_swap::bed_rows(&c.layers, seed, members, 0.5, &[]);
        }
        let land = super::land::LandInput { layers: (&c.layers, seed), moisture: &c.moisture, bed_rows: &bed_rows };
        let mut cpu = Vec::new();
        super::land::huygens_step_landscape(
            &c.batch,
            &c.members,
            &c.params,
            &c.grid,
            c.noise.as_ref(),
            &land,
            &mut cpu,
        );
        let input = c.kernel_input(seed);
        let mut gpu = Vec::new();
        super::LandscapeKernel::run_landscape(k, &input, &land, &mut gpu, 1)?;
        let (max_rel_error, bitwise_equal) = compare(&c.batch, &cpu, &gpu);
        let saved = k.max_chunk_vertices();
        k.set_max_chunk_vertices(997);
        let mut chunked = Vec::new();
        let r = super::LandscapeKernel::run_landscape(k, &input, &land, &mut chunked, 1);
        k.set_max_chunk_vertices(saved);
        r?;
        out.push(VerifyCase {
            seed,
            members,
            vertices: c.batch.vertices(),
            noise: channels > 0,
            landscape: true,
            max_rel_error,
            bitwise_equal,
            chunked_equal: chunked == gpu,
        });
    }
    Ok(out)
}

/// A random case of the landscape mode: [`random_case_with`]'s rings, members, wind grid and
/// lattice, on a random landscape (fuel models of several kinds, non-burnable and no-data cells,
/// slopes to 100 %, any aspect, a canopy on about half the cells so that surface, passive and
/// active crown fires all occur) and random member moistures (for odd seeds, a set per member
/// for FM1, one for FM10 and one for the rest: [`super::land::LandscapeLayers::with_moisture_groups`]).
pub struct LandscapeCase {
    pub batch: Batch,
    pub members: Vec<Member32>,
    pub params: StepParams32,
    pub grid: FieldGrid,
    pub noise: Option<NoiseLattice>,
    pub layers: super::land::LandscapeLayers,
    /// `layers.moisture_groups()` sets per member, member-major.
    pub moisture: Vec<super::land::MemberMoisture32>,
}

impl LandscapeCase {
    /// The kernel's input of this case (its grid's version: `seed`).
    pub fn kernel_input(&self, seed: u64) -> KernelInput<'_> {
        KernelInput {
            batch: &self.batch,
            members: &self.members,
            params: &self.params,
            grid: (&self.grid, seed),
            noise: self.noise.as_ref(),
        }
    }
}

/// [`LandscapeCase`] for `seed`.
pub fn random_landscape_case(seed: u64, members: usize, channels: u32) -> LandscapeCase {
    use crate::behave::crown::CrownMethod;
    use crate::behave::surface::FuelMoisture;
    use crate::fire::landscape_model::LandscapeOptions;
    use crate::landscape::{Landscape, LandscapeGrid};
    let (batch, ms, params, grid, noise) = random_case_with(seed, members, channels);
    let mut r = CounterRng::new(seed, 1, 78);
    let g = LandscapeGrid { ncols: 95, nrows: 87, x_min_m: -4700.0, y_min_m: -4400.0, cell_m: 100.0 };
    let mut land = Landscape::uniform(g, 102, 0.0, 0.0);
    let fuels = [102u16, 165, 1, 4, 145, 122, 10, 183, 98, 91, 0];
    for i in 0..g.len() {
        land.fuel_model[i] = fuels[(r.next_u64() % fuels.len() as u64) as usize];
        land.slope_pct[i] = if r.uniform() < 0.2 { 0.0 } else { (100.0 * r.uniform()) as f32 };
        land.aspect_deg[i] = (360.0 * r.uniform()) as f32;
        if r.uniform() < 0.5 {
            land.canopy_cover_pct[i] = (20.0 + 70.0 * r.uniform()) as f32;
            land.canopy_height_m[i] = (8.0 + 20.0 * r.uniform()) as f32;
            land.canopy_base_height_m[i] = (0.2 + 5.0 * r.uniform()) as f32;
            land.canopy_bulk_density_kg_per_m3[i] = (0.03 + 0.3 * r.uniform()) as f32;
        }
    }
    land.has_canopy = true;
    // the crown method from the seed: all three are exercised across the cases
    let opt = LandscapeOptions {
        crown_method: match seed % 3 {
            0 => CrownMethod::Cruz,
            1 => CrownMethod::ScottReinhardt,
            _ => CrownMethod::Finney,
        },
        ..LandscapeOptions::default()
    };
    let layers = super::land::LandscapeLayers::from_landscape(&land, crate::math::Point::new(0.0, 0.0), &opt);
    // odd seeds: three moisture sets per member (FM1's, FM10's, and one for 102 and the rest)
    let group_codes: &[u16] = if seed % 2 == 1 { &[102, 1, 10] } else { &[] };
    let layers = layers.with_moisture_groups(group_codes);
    let moisture: Vec<_> = (0..members * layers.moisture_groups())
        .map(|_| {
            let d = 3.0 + 9.0 * r.uniform();
            let m = FuelMoisture {
                m1h_pct: d,
                m10h_pct: d + 1.0,
                m100h_pct: d + 2.0,
                herb_pct: 30.0 + 120.0 * r.uniform(),
                woody_pct: 60.0 + 100.0 * r.uniform(),
            };
            super::land::MemberMoisture32::from_pct(&m)
        })
        .collect();
    // moistures per fuel model (`.fms`) for three of the models, FM10 among them (the crown
    // rate's bed takes the moistures of the crowning cell's model, not FM10's row)
    let mut table = crate::weather::MoistureTable::uniform(FuelMoisture {
        m1h_pct: 6.0,
        m10h_pct: 7.0,
        m100h_pct: 8.0,
        herb_pct: 60.0,
        woody_pct: 90.0,
    });
    for code in [165u16, 4, 10] {
        let f = 0.5 + 1.5 * r.uniform();
        let live = 0.5 + 1.5 * r.uniform();
        let d = &table.default;
        let m = FuelMoisture {
            m1h_pct: d.m1h_pct * f,
            m10h_pct: d.m10h_pct * f,
            m100h_pct: d.m100h_pct * f,
            herb_pct: d.herb_pct * live,
            woody_pct: d.woody_pct * live,
        };
        table.by_model.insert(code, m);
    }
    let layers = layers.with_moisture_table(&table);
    LandscapeCase { batch, members: ms, params, grid, noise, layers, moisture }
}
