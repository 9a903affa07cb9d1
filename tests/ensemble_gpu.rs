//! The WGSL kernels: they parse and validate with naga (no GPU needed), their structs match the
//! Rust mirrors, and on a GPU adapter (lavapipe in CI) they agree with the CPU mirror.
//!
//! GPU tests skip with a notice when no adapter exists, and fail when FIREFRONT_REQUIRE_GPU=1.

use firefront::ensemble::kernel::cpu::huygens_step;
use firefront::ensemble::kernel::gpu::GpuKernel;
use firefront::ensemble::kernel::layout::{Member32, StepParams32};
use firefront::ensemble::kernel::verify::{compare, random_case, REL_TOLERANCE};
use firefront::ensemble::kernel::{HuygensKernel, KernelInput};

/// Every `.wgsl` file under `src/` (each kernel keeps its shader in its own module folder).
fn shader_sources() -> Vec<(String, String)> {
    fn walk(dir: &std::path::Path, out: &mut Vec<(String, String)>) {
        for e in std::fs::read_dir(dir).expect("read src/").flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "wgsl") {
                out.push((p.display().to_string(), std::fs::read_to_string(&p).expect("read shader")));
            }
        }
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut v = Vec::new();
    walk(&dir, &mut v);
    v.sort();
    assert!(!v.is_empty(), "no shaders found in {}", dir.display());
    v
}

#[test]
fn every_shader_parses_and_validates_with_naga() {
    for (path, src) in shader_sources() {
        let module =
            naga::front::wgsl::parse_str(&src).unwrap_or_else(|e| panic!("{path}: {}", e.emit_to_string(&src)));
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
    let src = firefront::ensemble::kernel::HUYGENS_WGSL;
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
        ("member_base", offset_of!(StepParams32, member_base)),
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
    // per-vertex arrays are vec2<f32> and u32, member offsets u32, the field grid vec4<f32>
    assert_eq!(size_of::<[f32; 2]>(), 8);
    assert_eq!(size_of::<[f32; 4]>(), 16);
}

fn gpu() -> Option<GpuKernel> {
    match GpuKernel::new(true) {
        Ok(k) => {
            let a = k.summary();
            eprintln!("GPU adapter: {} ({})", a.name, a.device_type);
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

/// The GPU's step of a random case against the CPU mirror: its largest relative error (and the
/// mirror's positions).
fn against_mirror(k: &mut GpuKernel, seed: u64, channels: u32, members: usize) -> (f64, Vec<[f32; 2]>) {
    let (batch, ms, params, grid, noise) =
        firefront::ensemble::kernel::verify::random_case_with(seed, members, channels);
    let mut cpu = Vec::new();
    huygens_step(&batch, &ms, &params, &grid, noise.as_ref(), &mut cpu);
    let mut out = Vec::new();
    k.run(
        &KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, seed), noise: noise.as_ref() },
        &mut out,
        1,
    )
    .expect("gpu step");
    let (worst, same) = compare(&batch, &cpu, &out);
    eprintln!(
        "seed {seed}, {channels} lattice channel(s): {} vertices, max rel. error {worst:.2e}, bitwise equal {:.1} %",
        batch.vertices(),
        100.0 * same
    );
    (worst, cpu)
}

#[test]
fn gpu_agrees_with_the_cpu_mirror_on_random_inputs() {
    let Some(mut k) = gpu() else { return };
    for (seed, members, noise) in [(1u64, 40usize, false), (2, 123, true), (3, 1, true)] {
        let (worst, _) = against_mirror(&mut k, seed, noise as u32, members);
        // f32 with the WGSL spec's 2.5 ULP division/sqrt and implementation-defined exp
        assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
    }
}

#[test]
fn gpu_agrees_with_the_cpu_mirror_with_a_direction_lattice() {
    let Some(mut k) = gpu() else { return };
    for (seed, members) in [(21u64, 60usize), (22, 1)] {
        let (worst, cpu) = against_mirror(&mut k, seed, 2, members);
        assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
        // and the direction channel matters: the same case without it moves the vertices elsewhere
        let (batch, ms, mut p1, grid, noise) = firefront::ensemble::kernel::verify::random_case_with(seed, members, 2);
        assert_eq!(p1.noise_on, 2);
        p1.noise_on = 1;
        let mut without = Vec::new();
        huygens_step(&batch, &ms, &p1, &grid, noise.as_ref(), &mut without);
        assert_ne!(cpu, without);
    }
}

#[test]
fn gpu_agrees_with_the_cpu_mirror_with_a_speed_lattice() {
    let Some(mut k) = gpu() else { return };
    for (seed, members) in [(23u64, 60usize), (24, 1)] {
        let (worst, cpu) = against_mirror(&mut k, seed, 3, members);
        assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
        // the speed channel matters: without it (two channels) the vertices move elsewhere
        let (batch, ms, mut p1, grid, noise) = firefront::ensemble::kernel::verify::random_case_with(seed, members, 3);
        assert_eq!(p1.noise_on, 3);
        p1.noise_on = 2;
        let mut without = Vec::new();
        let mut two = noise.clone().expect("lattice");
        two.channels = 2;
        two.factors = two.factors.chunks(3).flat_map(|c| [c[0], c[1]]).collect();
        huygens_step(&batch, &ms, &p1, &grid, Some(&two), &mut without);
        assert_ne!(cpu, without);
    }
}

#[test]
fn chunked_and_2d_dispatch_give_the_same_result() {
    let Some(mut k) = gpu() else { return };
    let (batch, ms, params, grid, noise) = random_case(9, 200, true);
    let mut whole = Vec::new();
    k.run(
        &KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, 1), noise: noise.as_ref() },
        &mut whole,
        1,
    )
    .expect("gpu step");
    k.set_max_chunk_vertices(700); // many chunks of whole members
    let mut chunked = Vec::new();
    k.run(
        &KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, 1), noise: noise.as_ref() },
        &mut chunked,
        1,
    )
    .expect("gpu chunked step");
    assert_eq!(whole, chunked);
}

#[test]
fn gpu_is_deterministic_run_to_run() {
    let Some(mut k) = gpu() else { return };
    let (batch, ms, params, grid, noise) = random_case(5, 64, true);
    let mut a = Vec::new();
    let mut b = Vec::new();
    k.run(
        &KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, 1), noise: noise.as_ref() },
        &mut a,
        1,
    )
    .expect("gpu step");
    k.run(
        &KernelInput { batch: &batch, members: &ms, params: &params, grid: (&grid, 1), noise: noise.as_ref() },
        &mut b,
        1,
    )
    .expect("gpu step");
    assert_eq!(a, b);
}

#[test]
fn auto_never_picks_a_cpu_type_adapter() {
    use firefront::ensemble::{Backend, BackendChoice};
    let (b, notice) = Backend::select(BackendChoice::Auto).expect("auto always gives a backend");
    match b.adapter() {
        Some(a) => assert_ne!(a.device_type, "Cpu", "auto picked {a:?}"),
        None => {
            assert_eq!(b.name(), "cpu");
            assert!(notice.is_some_and(|n| n.contains("using the CPU")));
        }
    }
    // an explicit gpu request takes any adapter, lavapipe included, or fails with a message
    match Backend::select(BackendChoice::Gpu) {
        Ok((g, _)) => assert_eq!(g.name(), "gpu"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains("--backend gpu"), "{e}");
        }
    }
}
