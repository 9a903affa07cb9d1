//! The WGSL kernels: they parse and validate with naga (no GPU needed), their structs match the
//! Rust mirrors, and on a GPU adapter (lavapipe in CI) they agree with the CPU mirror.
//!
//! GPU tests skip with a notice when no adapter exists, and fail when FIREFRONT_REQUIRE_GPU=1.

use firefront::ensemble::cpu::huygens::huygens_step;
use firefront::ensemble::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use firefront::ensemble::rng::CounterRng;

fn shader_sources() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("shaders/")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .map(|p| (p.display().to_string(), std::fs::read_to_string(&p).expect("read shader")))
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no shaders found in {}", dir.display());
    v
}

#[test]
fn every_shader_parses_and_validates_with_naga() {
    for (path, src) in shader_sources() {
        let module = naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{path}: {}", e.emit_to_string(&src)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{path}: {e:?}"));
    }
}

/// (member name, offset) of a WGSL struct, and its size.
fn wgsl_struct(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name) {
            if let naga::TypeInner::Struct { members, span } = &ty.inner {
                return (members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect(), *span);
            }
        }
    }
    panic!("struct {name} not in the shader")
}

#[test]
fn rust_and_wgsl_struct_layouts_match() {
    use std::mem::{offset_of, size_of};
    let src = firefront::ensemble::gpu::HUYGENS_WGSL;
    let module = naga::front::wgsl::parse_str(src).expect("parse");
    let (members, span) = wgsl_struct(&module, "Params");
    let rust: Vec<(&str, usize)> = vec![
        ("vertex_count", offset_of!(StepParams32, vertex_count)),
        ("dt_min", offset_of!(StepParams32, dt_min)),
        ("lb_max", offset_of!(StepParams32, lb_max)),
        ("field_nx", offset_of!(StepParams32, field_nx)),
        ("field_ny", offset_of!(StepParams32, field_ny)),
        ("field_x0_m", offset_of!(StepParams32, field_x0_m)),
        ("field_y0_m", offset_of!(StepParams32, field_y0_m)),
        ("field_cell_m", offset_of!(StepParams32, field_cell_m)),
        ("noise_nx", offset_of!(StepParams32, noise_nx)),
        ("noise_ny", offset_of!(StepParams32, noise_ny)),
        ("noise_x0_m", offset_of!(StepParams32, noise_x0_m)),
        ("noise_y0_m", offset_of!(StepParams32, noise_y0_m)),
        ("noise_spacing_m", offset_of!(StepParams32, noise_spacing_m)),
        ("noise_on", offset_of!(StepParams32, noise_on)),
        ("row_stride", offset_of!(StepParams32, row_stride)),
        ("_pad", offset_of!(StepParams32, _pad)),
    ];
    assert_eq!(members.len(), rust.len(), "Params: field count");
    for ((wn, wo), (rn, ro)) in members.iter().zip(&rust) {
        assert_eq!((wn.as_str(), *wo as usize), (*rn, *ro), "Params field");
    }
    assert_eq!(span as usize, size_of::<StepParams32>());

    let (members, span) = wgsl_struct(&module, "Member");
    let rust = [
        ("ros_factor", offset_of!(Member32, ros_factor)),
        ("wind_speed_add_m_per_s", offset_of!(Member32, wind_speed_add_m_per_s)),
        ("dir_sin", offset_of!(Member32, dir_sin)),
        ("dir_cos", offset_of!(Member32, dir_cos)),
    ];
    assert_eq!(members.len(), rust.len());
    for ((wn, wo), (rn, ro)) in members.iter().zip(&rust) {
        assert_eq!((wn.as_str(), *wo as usize), (*rn, *ro), "Member field");
    }
    assert_eq!(span as usize, size_of::<Member32>());
    // per-vertex arrays are vec2<f32>, vec2<u32>, u32, and the field grid vec4<f32>
    assert_eq!(size_of::<[f32; 2]>(), 8);
    assert_eq!(size_of::<[u32; 2]>(), 8);
    assert_eq!(size_of::<[f32; 4]>(), 16);
}

fn gpu() -> Option<firefront::ensemble::gpu::GpuKernel> {
    match firefront::ensemble::gpu::GpuKernel::new(true) {
        Ok(k) => {
            eprintln!("GPU adapter: {} ({:?})", k.info().name, k.info().device_type);
            Some(k)
        }
        Err(e) => {
            if std::env::var("FIREFRONT_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("FIREFRONT_REQUIRE_GPU=1 but no GPU adapter: {e}");
            }
            eprintln!("skipping GPU test: no adapter ({e})");
            None
        }
    }
}

/// A random ensemble: members with wobbly rings, random perturbations, a random field grid.
fn random_case(seed: u64, members: usize, noise_on: bool) -> (Batch, Vec<Member32>, StepParams32, FieldGrid, Option<NoiseLattice>) {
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
            factors: (0..members as u32 * nx * ny).map(|_| (0.2 * r.normal()).exp() as f32).collect(),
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
        noise_on: noise_on as u32,
        row_stride: 0,
        _pad: 0,
    };
    (batch, ms, params, grid, noise)
}

/// Compare GPU and CPU displacements: the error vector relative to the displacement's length
/// (floored at 1 mm so a zero displacement compares absolutely, plus the f32 resolution of the
/// position). Returns (max relative error, bitwise-equal fraction).
fn compare(batch: &Batch, cpu: &[[f32; 2]], gpu: &[[f32; 2]]) -> (f64, f64) {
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
        let size = dc[0].hypot(dc[1]).max(1e-3) + 1e-6 * q[0].abs().max(q[1].abs()) as f64;
        worst = worst.max((dc[0] - dg[0]).hypot(dc[1] - dg[1]) / size);
    }
    (worst, same as f64 / cpu.len() as f64)
}

#[test]
fn gpu_agrees_with_the_cpu_mirror_on_random_inputs() {
    let Some(mut k) = gpu() else { return };
    for (seed, members, noise) in [(1u64, 40usize, false), (2, 123, true), (3, 1, true)] {
        let (batch, ms, params, grid, noise) = random_case(seed, members, noise);
        let mut cpu = Vec::new();
        huygens_step(&batch, &ms, &params, &grid, noise.as_ref(), &mut cpu);
        let mut out = Vec::new();
        k.step(&batch, &ms, &params, (&grid, seed), noise.as_ref(), &mut out, 1).expect("gpu step");
        let (worst, same) = compare(&batch, &cpu, &out);
        eprintln!("seed {seed}: {} vertices, max rel. error {worst:.2e}, bitwise equal {:.1} %", batch.vertices(), 100.0 * same);
        // f32 with the WGSL spec's 2.5 ULP division/sqrt and implementation-defined exp
        assert!(worst < 1e-3, "seed {seed}: max relative error {worst}");
    }
}

#[test]
fn chunked_and_2d_dispatch_give_the_same_result() {
    let Some(mut k) = gpu() else { return };
    let (batch, ms, params, grid, noise) = random_case(9, 200, true);
    let mut whole = Vec::new();
    k.step(&batch, &ms, &params, (&grid, 1), noise.as_ref(), &mut whole, 1).expect("gpu step");
    k.set_max_chunk_vertices(700); // many chunks of whole members
    let mut chunked = Vec::new();
    k.step(&batch, &ms, &params, (&grid, 1), noise.as_ref(), &mut chunked, 1).expect("gpu chunked step");
    assert_eq!(whole, chunked);
}

#[test]
fn gpu_is_deterministic_run_to_run() {
    let Some(mut k) = gpu() else { return };
    let (batch, ms, params, grid, noise) = random_case(5, 64, true);
    let mut a = Vec::new();
    let mut b = Vec::new();
    k.step(&batch, &ms, &params, (&grid, 1), noise.as_ref(), &mut a, 1).expect("gpu step");
    k.step(&batch, &ms, &params, (&grid, 1), noise.as_ref(), &mut b, 1).expect("gpu step");
    assert_eq!(a, b);
}
