//! The landscape mode of the Huygens kernel (`huygens_landscape`): its WGSL structs match the
//! Rust mirrors (naga's layout, no GPU needed) and, on a GPU adapter (lavapipe in CI), the GPU
//! agrees with the CPU mirror. The mirror itself is checked against `behave::surface` in the
//! unit tests of `ensemble::kernel::land`.
//!
//! GPU tests skip with a notice when no adapter exists, and fail when FIREFRONT_REQUIRE_GPU=1.

use firefront::ensemble::kernel::gpu::GpuKernel;
use firefront::ensemble::kernel::land::{
    huygens_step_landscape, FuelRow32, LandCell32, LandInput, LandParams32, MemberMoisture32,
};
use firefront::ensemble::kernel::verify::{compare, random_landscape_case, REL_TOLERANCE};
use firefront::ensemble::kernel::{KernelInput, LandscapeKernel};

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

fn check(module: &naga::Module, name: &str, rust: &[(&str, usize)], size: usize) {
    let (members, span) = wgsl_struct(module, name);
    assert_eq!(members.len(), rust.len(), "{name}: field count");
    for ((wn, wo), (rn, ro)) in members.iter().zip(rust) {
        assert_eq!((wn.as_str(), *wo as usize), (*rn, *ro), "{name} field");
    }
    assert_eq!(span as usize, size, "{name}: size");
    assert_eq!(size % 4, 0);
}

#[test]
fn landscape_structs_match_the_shader() {
    use std::mem::{offset_of, size_of};
    let module = naga::front::wgsl::parse_str(firefront::ensemble::kernel::HUYGENS_WGSL).expect("parse");
    macro_rules! fields {
        ($t:ty: $($f:ident),*) => { [$((stringify!($f), offset_of!($t, $f))),*] };
    }
    check(
        &module,
        "LandParams",
        &fields!(LandParams32: land_nx, land_ny, land_x0_m, land_y0_m, land_cell_m, wind_limit, farsite_lb,
            crown_method, fm10_row, foliar_moisture_pct, wind_is_midflame, crown_farsite, moisture_groups, local_moisture,
            fuel_swaps, land_pad2),
        size_of::<LandParams32>(),
    );
    // a uniform buffer: a multiple of 16 bytes
    assert_eq!(size_of::<LandParams32>() % 16, 0);
    check(
        &module,
        "FuelRow",
        &fields!(FuelRow32: load_1h_lb_ft2, load_10h_lb_ft2, load_100h_lb_ft2, load_herb_lb_ft2, load_woody_lb_ft2,
            sav_1h_per_ft, sav_herb_per_ft, sav_woody_per_ft, heat_dead_btu_lb, heat_live_btu_lb, depth_ft, mx_dead,
            dynamic, ratio_1h, ratio_10h, ratio_100h, ratio_herb, ratio_woody, moisture_group, waf_unsheltered),
        size_of::<FuelRow32>(),
    );
    check(
        &module,
        "LandCell",
        &fields!(LandCell32: fuel_row, waf, slope_tan, upslope_sin, upslope_cos, crown_waf, cbh_m, cbd_kg_per_m3),
        size_of::<LandCell32>(),
    );
    check(
        &module,
        "MemberMoisture",
        &fields!(MemberMoisture32: m1h, m10h, m100h, herb, woody, moisture_pad0, moisture_pad1, moisture_pad2),
        size_of::<MemberMoisture32>(),
    );
    assert!(module.entry_points.iter().any(|e| e.name == "huygens_landscape"));
    assert!(module.entry_points.iter().any(|e| e.name == "huygens_step"));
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

/// One landscape step of case `c` on the GPU, with `land`'s layers and moistures.
fn gpu_step(
    k: &mut GpuKernel,
    c: &firefront::ensemble::kernel::verify::LandscapeCase,
    land: &LandInput,
    seed: u64,
) -> Vec<[f32; 2]> {
    let mut out = Vec::new();
    k.run_landscape(&c.kernel_input(seed), land, &mut out, 1).expect("gpu landscape step");
    out
}

#[test]
fn gpu_landscape_agrees_with_the_cpu_mirror() {
    let Some(mut k) = gpu() else { return };
    for (seed, members, channels) in [(31u64, 40usize, 0u32), (32, 123, 1), (33, 1, 2), (34, 300, 2), (35, 200, 3)] {
        let c = random_landscape_case(seed, members, channels);
        let land = LandInput::new((&c.layers, seed), &c.moisture);
        let mut cpu = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &land, &mut cpu);
        let out = gpu_step(&mut k, &c, &land, seed);
        let (worst, same) = compare(&c.batch, &cpu, &out);
        let moved = cpu.iter().zip(&c.batch.pos).filter(|(a, b)| a != b).count();
        eprintln!(
            "seed {seed}: {} vertices ({moved} moved), max rel. error {worst:.2e}, bitwise equal {:.1} %",
            c.batch.vertices(),
            100.0 * same
        );
        assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
        // the case exercises crown fire: without it some vertices move otherwise
        let mut surface_only = c.layers.clone();
        surface_only.params.crown_method = firefront::ensemble::kernel::land::CROWN_OFF;
        let off = LandInput::new((&surface_only, seed + 1000), &c.moisture);
        let mut cpu_off = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &off, &mut cpu_off);
        let crowned = cpu.iter().zip(&cpu_off).filter(|(a, b)| a != b).count();
        eprintln!("seed {seed}: {crowned} vertices move as crown fire");
        assert!(crowned > 0 || members == 1, "seed {seed}: no vertex crowned");
        // the case exercises both burning and still vertices
        assert!(moved > 0 && moved < c.batch.vertices() || members == 1, "seed {seed}: {moved} moved");
        // the paper entry point on the same buffers still gives its own result (the pipelines
        // do not share state that matters)
        let mut paper = Vec::new();
        firefront::ensemble::kernel::HuygensKernel::run(&mut k, &c.kernel_input(seed), &mut paper, 1)
            .expect("paper step");
        let mut paper_cpu = Vec::new();
        firefront::ensemble::kernel::cpu::huygens_step(
            &c.batch,
            &c.members,
            &c.params,
            &c.grid,
            c.noise.as_ref(),
            &mut paper_cpu,
        );
        assert!(compare(&c.batch, &paper_cpu, &paper).0 < REL_TOLERANCE);
    }
}

#[test]
fn gpu_landscape_re_uploads_changed_moistures() {
    let Some(mut k) = gpu() else { return };
    let mut c = random_landscape_case(41, 50, 0);
    let input = |c: &firefront::ensemble::kernel::verify::LandscapeCase| {
        (c.batch.clone(), c.members.clone(), c.params, c.grid.clone())
    };
    let (batch, members, params, grid) = input(&c);
    let ki = KernelInput { batch: &batch, members: &members, params: &params, grid: (&grid, 1), noise: None };
    let mut a = Vec::new();
    k.run_landscape(&ki, &LandInput::new((&c.layers, 1), &c.moisture), &mut a, 1).expect("step");
    for m in &mut c.moisture {
        m.m1h *= 1.5;
        m.m10h *= 1.5;
    }
    let mut b = Vec::new();
    k.run_landscape(&ki, &LandInput::new((&c.layers, 1), &c.moisture), &mut b, 1).expect("step");
    let mut cpu = Vec::new();
    let land = LandInput::new((&c.layers, 1), &c.moisture);
    huygens_step_landscape(&batch, &members, &params, &grid, None, &land, &mut cpu);
    assert_ne!(a, b);
    assert!(compare(&batch, &cpu, &b).0 < REL_TOLERANCE);
}

/// The CPU step takes each member's fuel beds from a table it fills once; vertex by vertex it
/// gives exactly what the per-vertex evaluation (the shader's way) gives.
#[test]
fn cpu_step_equals_the_per_vertex_evaluation() {
    use firefront::ensemble::kernel::land::landscape_vertex;
    use firefront::ensemble::kernel::layout::Batch;
    for (seed, members, channels) in [(51u64, 30usize, 0u32), (52, 7, 2), (53, 9, 3)] {
        let c = random_landscape_case(seed, members, channels);
        let land = LandInput::new((&c.layers, seed), &c.moisture);
        let mut step = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &land, &mut step);
        let noise = if c.params.noise_on != 0 { c.noise.as_ref() } else { None };
        let g = c.layers.moisture_groups();
        for v in 0..c.batch.vertices() {
            let m = c.batch.vertex_member[v];
            let [ip, inx] = Batch::neighbours(&c.batch.offsets, m - c.batch.member_base, v as u32);
            let one = landscape_vertex(
                c.batch.pos[v],
                c.batch.pos[ip as usize],
                c.batch.pos[inx as usize],
                m,
                &c.members[m as usize],
                &c.params,
                &c.grid,
                noise,
                &c.layers,
                &c.moisture[m as usize * g..(m as usize + 1) * g],
                &[],
            );
            assert_eq!(one, step[v], "seed {seed}, vertex {v}");
        }
    }
}

/// With `local_moisture` the lattice's first channel scales a vertex's moistures (in steps of
/// `LOCAL_MOISTURE_STEP`), not its rate: each vertex moves as it does without the lattice's
/// factor at moistures × that step's multiplier (to f32 rounding); the rate mode moves them otherwise;
/// and the GPU agrees with the CPU mirror.
#[test]
fn the_local_factor_on_the_moistures() {
    use firefront::ensemble::kernel::cpu::noise_values;
    use firefront::ensemble::kernel::land::{
        landscape_vertex, local_moisture_multiplier, local_moisture_steps, LOCAL_MOISTURE_MAX_STEPS,
    };
    use firefront::ensemble::kernel::layout::Batch;
    // the steps: the nearest whole number, bounded; NaN and ≤ 0 read as bounds or none
    assert_eq!(local_moisture_steps(1.0), 0);
    assert_eq!(local_moisture_steps((0.02f32 * 3.4).exp()), 3);
    assert_eq!(local_moisture_steps((-0.02f32 * 3.6).exp()), -4);
    assert_eq!(local_moisture_steps(1e9), LOCAL_MOISTURE_MAX_STEPS);
    assert_eq!(local_moisture_steps(0.0), -LOCAL_MOISTURE_MAX_STEPS);
    assert_eq!(local_moisture_steps(f32::NAN), 0);
    assert_eq!(local_moisture_steps(-1.0), 0);
    assert_eq!(local_moisture_multiplier(0), 1.0);
    let mut gpu = gpu();
    for (seed, members, channels) in [(61u64, 20usize, 1u32), (62, 9, 3)] {
        let c = random_landscape_case(seed, members, channels);
        let mut on_moisture = c.layers.clone();
        on_moisture.params.local_moisture = 1;
        let land = LandInput::new((&on_moisture, seed), &c.moisture);
        let mut step = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &land, &mut step);
        let rate_land = LandInput::new((&c.layers, seed + 500), &c.moisture);
        let mut on_rate = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &rate_land, &mut on_rate);
        let differ = step.iter().zip(&on_rate).filter(|(a, b)| a != b).count();
        assert!(differ > c.batch.vertices() / 4, "seed {seed}: {differ} of {} differ", c.batch.vertices());
        let g = c.layers.moisture_groups();
        // each vertex again without the lattice's factor: a lattice of 1s in its first channel,
        // the other channels as they are
        let mut lattice = c.noise.clone().expect("a lattice");
        let ch = lattice.channels as usize;
        for f in lattice.factors.iter_mut().step_by(ch) {
            *f = 1.0;
        }
        let (mut scaled, mut steps_seen) = (0, std::collections::BTreeSet::new());
        for v in 0..c.batch.vertices() {
            let m = c.batch.vertex_member[v];
            let q = c.batch.pos[v];
            let nv = noise_values(c.noise.as_ref(), m, q);
            let k = local_moisture_steps(nv.factor);
            steps_seen.insert(k);
            let by = local_moisture_multiplier(k);
            let mo: Vec<MemberMoisture32> = c.moisture[m as usize * g..(m as usize + 1) * g]
                .iter()
                .map(|x| MemberMoisture32 {
                    m1h: x.m1h * by,
                    m10h: x.m10h * by,
                    m100h: x.m100h * by,
                    herb: x.herb * by,
                    woody: x.woody * by,
                    ..*x
                })
                .collect();
            let [ip, inx] = Batch::neighbours(&c.batch.offsets, m - c.batch.member_base, v as u32);
            let want = landscape_vertex(
                q,
                c.batch.pos[ip as usize],
                c.batch.pos[inx as usize],
                m,
                &c.members[m as usize],
                &c.params,
                &c.grid,
                Some(&lattice),
                &c.layers,
                &mo,
                &[],
            );
            // (to f32 rounding: the kernel scales the row's moistures, here the member's)
            let moved = |p: [f32; 2]| [(p[0] - q[0]) as f64, (p[1] - q[1]) as f64];
            let (a, b) = (moved(step[v]), moved(want));
            let gap = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(gap <= 1e-4 * b[0].hypot(b[1]).max(1e-3), "seed {seed}, vertex {v}: {a:?} against {b:?}");
            scaled += (k != 0) as usize;
        }
        eprintln!("seed {seed}: {scaled} vertices at a moisture step ≠ 0, steps {steps_seen:?}");
        assert!(scaled > c.batch.vertices() / 2 && steps_seen.len() > 5, "seed {seed}");
        if let Some(k) = gpu.as_mut() {
            let out = gpu_step(k, &c, &land, seed);
            let (worst, same) = compare(&c.batch, &step, &out);
            eprintln!("seed {seed}: GPU against CPU, max rel. error {worst:.2e}, bitwise equal {:.1} %", 100.0 * same);
            assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
        }
    }
}

/// Fuel swaps (`ensemble::fuel_swap`, `forecast --landscape --fuel-swap P`): member m burns the
/// cells of fuel row r with the bed of row `bed_rows[m × rows + r]` at r's moistures, and an open
/// cell with the unsheltered WAF of that bed's depth. Each vertex moves exactly as the same
/// vertex without swaps on layers whose row r holds the neighbour's bed (r's moisture ratios and
/// group kept, FM10's crown row kept) and whose open cells take the neighbour's WAF, computed
/// from its depth here; P = 0 changes nothing; the GPU agrees with the CPU mirror.
#[test]
fn fuel_swaps_burn_a_neighbours_bed_at_the_places_moistures() {
    use firefront::behave::fuel_models::{lookup, Fuel};
    use firefront::behave::waf;
    use firefront::ensemble::fuel_swap::{bed_rows, missing_codes};
    use firefront::ensemble::kernel::land::{landscape_vertex, NO_FUEL};
    use firefront::ensemble::kernel::layout::Batch;
    let mut gpu = gpu();
    for (seed, members, channels) in [(71u64, 24usize, 1u32), (72, 11, 3)] {
        let c = random_landscape_case(seed, members, channels);
        let swapped = c.layers.clone().with_fuel_swaps(&missing_codes(&c.layers.fuel_codes, &[]));
        let rows = swapped.fuel_table.len();
        let plain_rows = c.layers.fuel_table.len();
        assert!(rows > plain_rows, "the neighbours' rows were added");
        let table = bed_rows(&swapped, seed, members, 0.5, &[]);
        assert_eq!(table.len(), members * rows);
        let land = LandInput { layers: (&swapped, 10 * seed), moisture: &c.moisture, bed_rows: &table };
        let mut step = Vec::new();
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &land, &mut step);
        let mut plain = Vec::new();
        let plain_land = LandInput::new((&c.layers, 10 * seed + 1), &c.moisture);
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &plain_land, &mut plain);
        // P = 0: every member's bed rows are the identity, and the step is the plain one
        let none = bed_rows(&swapped, seed, members, 0.0, &[]);
        assert!(none.iter().enumerate().all(|(k, &b)| b as usize == k % rows));
        let mut unswapped = Vec::new();
        let none_land = LandInput { layers: (&swapped, 10 * seed + 2), moisture: &c.moisture, bed_rows: &none };
        huygens_step_landscape(&c.batch, &c.members, &c.params, &c.grid, c.noise.as_ref(), &none_land, &mut unswapped);
        assert_eq!(unswapped, plain, "seed {seed}: P = 0");
        // the oracle: per member, layers without swaps whose rows hold the beds it burns
        let g = c.layers.moisture_groups();
        let depth = |code: u16| match lookup(&code.to_string()) {
            Some(Fuel::Burnable(m)) => m.depth_ft,
            _ => unreachable!("a neighbour is a standard burnable model"),
        };
        let open = c.layers.cells.iter().zip(&c.layers.waf_from_depth).filter(|(c, &o)| o && c.fuel_row != NO_FUEL);
        assert!(open.count() > 100, "seed {seed}: the case has open cells");
        let oracle: Vec<_> = (0..members)
            .map(|m| {
                let mut l = c.layers.clone();
                // FM10's crown bed stays FM10's whatever its cells burn as
                l.fuel_table.push(c.layers.fuel_table[c.layers.params.fm10_row as usize]);
                l.params.fm10_row = (l.fuel_table.len() - 1) as u32;
                for r in 0..plain_rows {
                    let b = table[m * rows + r] as usize;
                    let keep = c.layers.fuel_table[r];
                    l.fuel_table[r] = FuelRow32 {
                        ratio_1h: keep.ratio_1h,
                        ratio_10h: keep.ratio_10h,
                        ratio_100h: keep.ratio_100h,
                        ratio_herb: keep.ratio_herb,
                        ratio_woody: keep.ratio_woody,
                        moisture_group: keep.moisture_group,
                        ..swapped.fuel_table[b]
                    };
                }
                for (cell, &from_depth) in l.cells.iter_mut().zip(&c.layers.waf_from_depth) {
                    if from_depth && cell.fuel_row != NO_FUEL {
                        let code = swapped.fuel_codes[table[m * rows + cell.fuel_row as usize] as usize];
                        cell.waf = waf::wind_adjustment_factor(depth(code).max(0.01), &Default::default()) as f32;
                    }
                }
                l
            })
            .collect();
        let mut differ = 0;
        for v in 0..c.batch.vertices() {
            let m = c.batch.vertex_member[v] as usize;
            let [ip, inx] = Batch::neighbours(&c.batch.offsets, m as u32 - c.batch.member_base, v as u32);
            let want = landscape_vertex(
                c.batch.pos[v],
                c.batch.pos[ip as usize],
                c.batch.pos[inx as usize],
                m as u32,
                &c.members[m],
                &c.params,
                &c.grid,
                c.noise.as_ref(),
                &oracle[m],
                &c.moisture[m * g..(m + 1) * g],
                &[],
            );
            assert_eq!(step[v], want, "seed {seed}, vertex {v}");
            differ += (step[v] != plain[v]) as usize;
        }
        eprintln!("seed {seed}: {differ} of {} vertices move otherwise with swaps", c.batch.vertices());
        assert!(differ > c.batch.vertices() / 10, "seed {seed}: the swaps matter");
        // (the layers' versions differ from case to case: a GPU backend uploads them anew)
        if let Some(k) = gpu.as_mut() {
            let out = gpu_step(k, &c, &land, seed);
            let (worst, same) = compare(&c.batch, &step, &out);
            eprintln!("seed {seed}: GPU against CPU, max rel. error {worst:.2e}, bitwise equal {:.1} %", 100.0 * same);
            assert!(worst < REL_TOLERANCE, "seed {seed}: max relative error {worst}");
            // and without swaps again (the bed rows are re-uploaded)
            let out = gpu_step(k, &c, &plain_land, seed);
            assert!(compare(&c.batch, &plain, &out).0 < REL_TOLERANCE, "seed {seed}: unswapped after swapped");
        }
    }
}
