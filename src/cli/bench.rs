//! `firefront bench`: the ensemble backends on a sweep of members × vertices.

use clap::Args;
use firefront::ensemble::bench::{bench_case, BenchRow, KERNEL_BYTES_PER_VERTEX};
use firefront::ensemble::kernel::gpu::{list_adapters as wgpu_adapters, GpuKernel};
use firefront::ensemble::kernel::verify::{verify_gpu, VerifyCase, REL_TOLERANCE};
use firefront::ensemble::{Backend, BackendChoice};
use firefront::error::Error;
use firefront::Result;

// allow_hyphen_values: `--steps -1` or `--steps -inf` is then refused as a bad value of
// --steps (naming the flag), not as an unknown argument `-1` or `-i`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Member counts to sweep (comma-separated).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_value = "64,256,1024,4096")]
    pub members: Vec<usize>,
    /// Vertices per member to sweep (comma-separated).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, default_value = "256,1024")]
    pub vertices: Vec<usize>,
    /// Steps timed per case.
    #[arg(long, allow_hyphen_values = true, default_value_t = 5)]
    pub steps: usize,
    /// Which rows: any of cpu-1, cpu-all, gpu (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "cpu-1,cpu-all,gpu")]
    pub modes: Vec<String>,
    /// Let the gpu rows run on a CPU-type adapter (lavapipe) when no real GPU exists.
    #[arg(long = "allow-cpu-adapter")]
    pub allow_cpu_adapter: bool,
    /// Before timing, check the GPU kernel against its CPU mirror on random inputs (exit 1 on a
    /// mismatch); with --modes gpu only this check and the GPU rows run.
    #[arg(long)]
    pub verify: bool,
    /// List the wgpu adapters and exit.
    #[arg(long)]
    pub adapters: bool,
    /// Print JSON (one object with all rows) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Seed of the bench fields and members.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1)]
    pub seed: u64,
}

// Long by design: one straight pass: check the flags, verify, then one block per bench mode and the table; splitting it would scatter the flag checks from the rows they guard.
pub fn run(a: BenchArgs) -> Result<()> {
    for m in &a.modes {
        if !["cpu-1", "cpu-all", "gpu"].contains(&m.as_str()) {
            return Err(Error::usage("--modes", format!("expected cpu-1, cpu-all or gpu (got `{m}`)")));
        }
    }
    if let Some(&m) = a.members.iter().find(|&&m| m == 0 || m > 65_536) {
        return Err(Error::usage("--members", format!("each must be between 1 and 65536 (got {m})")));
    }
    if let Some(&v) = a.vertices.iter().find(|&&v| !(3..=1 << 20).contains(&v)) {
        return Err(Error::usage("--vertices", format!("each must be between 3 and 1048576 (got {v})")));
    }
    let (mmax, vmax) = (a.members.iter().max().copied().unwrap_or(1), a.vertices.iter().max().copied().unwrap_or(3));
    if mmax * vmax > 1 << 26 {
        return Err(Error::usage(
            "--members/--vertices",
            format!("{mmax} members × {vmax} vertices is more than 2^26 (67 M) vertices in one case"),
        ));
    }
    // the largest case's member and vertex arrays (host copies and the kernel's buffers)
    firefront::budget::check(
        "--members/--vertices",
        &format!("{mmax} members × {vmax} vertices"),
        mmax as f64 * vmax as f64 * KERNEL_BYTES_PER_VERTEX * 4.0,
    )?;
    if a.steps == 0 || a.steps > 10_000 {
        return Err(Error::usage("--steps", format!("must be between 1 and 10000 (got {})", a.steps)));
    }
    if a.adapters {
        list_adapters();
        return Ok(());
    }
    let mut rows: Vec<BenchRow> = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    let verified = if a.verify { Some(verify(a.allow_cpu_adapter)?) } else { None };
    let cases: Vec<(usize, usize)> = a.members.iter().flat_map(|&m| a.vertices.iter().map(move |&v| (m, v))).collect();
    for mode in &a.modes {
        match mode.as_str() {
            "cpu-1" => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .map_err(|e| Error::Runtime(format!("cannot build a 1-thread pool: {e}")))?;
                for &(m, v) in &cases {
                    let mut row = pool.install(|| bench_case(&mut Backend::Cpu, m, v, a.steps, a.seed))?;
                    row.mode = "cpu-1".into();
                    rows.push(row);
                }
            }
            "cpu-all" => {
                for &(m, v) in &cases {
                    let mut row = bench_case(&mut Backend::Cpu, m, v, a.steps, a.seed)?;
                    row.mode = "cpu-all".into();
                    rows.push(row);
                }
            }
            _ => {
                let choice = if a.allow_cpu_adapter { BackendChoice::Gpu } else { BackendChoice::Auto };
                let (mut backend, notice) = match Backend::select(choice) {
                    Ok(x) => x,
                    Err(e) => {
                        notes.push(format!("gpu: skipped ({e})"));
                        continue;
                    }
                };
                if backend.name() != "gpu" {
                    notes.push(format!("gpu: skipped ({})", notice.unwrap_or_else(|| "no real GPU".into())));
                    continue;
                }
                for &(m, v) in &cases {
                    rows.push(bench_case(&mut backend, m, v, a.steps, a.seed)?);
                }
            }
        }
    }
    if a.json {
        let doc = serde_json::json!({
            "unit": "member-vertex-steps per second",
            "kernel_bytes_per_vertex": KERNEL_BYTES_PER_VERTEX,
            "cpu_threads_available": rayon::current_num_threads(),
            "rows": rows,
            "verify": verified,
            "notes": notes,
        });
        println!("{}", serde_json::to_string_pretty(&doc).expect("json"));
        return Ok(());
    }
    println!(
        "{:<8} {:>3} {:>7} {:>8} {:>13} {:>9} {:>13} {:>8} {:>8} {:>8}",
        "mode", "thr", "members", "vertices", "kernel Mvs/s", "GB/s", "e2e Mvs/s", "kern %", "xfer %", "topo %"
    );
    for r in &rows {
        let pct = |x: f64| 100.0 * x / r.e2e_s.max(1e-12);
        println!(
            "{:<8} {:>3} {:>7} {:>8} {:>13.1} {:>9.1} {:>13.2} {:>8.1} {:>8.1} {:>8.1}",
            r.mode,
            r.threads,
            r.members,
            r.vertices,
            r.kernel_mvs_per_s / 1e6,
            r.kernel_gb_per_s,
            r.e2e_mvs_per_s / 1e6,
            pct(r.e2e_kernel_s),
            pct(r.e2e_transfer_s),
            pct(r.e2e_topology_s)
        );
    }
    if let Some(r) = rows.iter().find(|r| r.adapter.is_some()) {
        println!("gpu adapter: {}", r.adapter.as_deref().unwrap_or("?"));
    }
    for n in notes {
        println!("{n}");
    }
    println!("(Mvs/s = million member-vertex-steps per second; GB/s at {KERNEL_BYTES_PER_VERTEX} B per vertex; e2e = pack + kernel + transfers + topology)");
    Ok(())
}

fn list_adapters() {
    let list = wgpu_adapters();
    if list.is_empty() {
        println!("no wgpu adapter (or a build without the `gpu` feature)");
    }
    for a in list {
        println!("{} | {} | {} | {}", a.name, a.device_type, a.backend, a.driver);
    }
}

/// GPU kernel vs CPU mirror on random inputs; an error (exit 1) on any mismatch.
fn verify(allow_cpu_adapter: bool) -> Result<Vec<VerifyCase>> {
    let mut k = GpuKernel::new(allow_cpu_adapter)
        .map_err(|e| Error::usage("--verify", format!("no GPU adapter to verify: {e}")))?;
    let cases = verify_gpu(&mut k)?;
    let adapter = k.summary();
    eprintln!("verify on {} ({}):", adapter.name, adapter.device_type);
    eprintln!(
        "{:>5} {:>6} {:>8} {:>9} {:>6} {:>14} {:>10} {:>8}",
        "seed", "mode", "members", "vertices", "noise", "max rel. err", "bitwise %", "chunked"
    );
    let mut ok = true;
    for c in &cases {
        let pass = c.max_rel_error < REL_TOLERANCE && c.chunked_equal;
        ok &= pass;
        eprintln!(
            "{:>5} {:>6} {:>8} {:>9} {:>6} {:>14.2e} {:>10.2} {:>8} {}",
            c.seed,
            if c.landscape { "land" } else { "paper" },
            c.members,
            c.vertices,
            c.noise,
            c.max_rel_error,
            100.0 * c.bitwise_equal,
            if c.chunked_equal { "same" } else { "DIFFERS" },
            if pass { "ok" } else { "FAIL" }
        );
    }
    if !ok {
        return Err(Error::Runtime(format!("GPU and CPU disagree beyond the relative tolerance {REL_TOLERANCE}")));
    }
    Ok(cases)
}
