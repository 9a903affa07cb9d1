//! CPU mirror of `huygens.wgsl`: one Huygens step (eq. 2–3) of every vertex of a
//! [`Batch`], in `f32`, over rayon. The ellipse and eq. 3 are the f64 engine's own generic code
//! ([`crate::fire::ellipse`], [`crate::fire::richards`]) at `f32`; what is written here is the
//! shader's part around them (field lookup, member perturbation, noise).

use crate::ensemble::kernel::layout::{Batch, FieldGrid, Member32, NoiseLattice, StepParams32};
use crate::fire::ellipse::EllipseParams;
use crate::fire::richards::spread_rate_sc;
use rayon::prelude::*;

/// WGSL `floor`: the same value as `f32::floor`, without a libm call on x86-64 baselines that
/// lack SSE4.1 (exact for |x| < 2³¹; beyond, and for NaN, `f32::floor` itself).
#[inline]
pub fn floor(x: f32) -> f32 {
    if x.abs() < 2_147_483_648.0 {
        let t = x as i32 as f32;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x.floor()
    }
}

/// `sample_field` of the shader.
#[inline]
pub fn sample_field(grid: &FieldGrid, q: [f32; 2]) -> [f32; 4] {
    let fx = floor((q[0] - grid.x0_m) / grid.cell_m);
    let fy = floor((q[1] - grid.y0_m) / grid.cell_m);
    let ix = fx.clamp(0.0, (grid.nx - 1) as f32) as u32;
    let iy = fy.clamp(0.0, (grid.ny - 1) as f32) as u32;
    grid.cells[(iy * grid.nx + ix) as usize]
}

/// `noise_factor` of the shader: channel 0 of the lattice (1 when off).
#[inline]
pub fn noise_factor(noise: Option<&NoiseLattice>, m: u32, q: [f32; 2]) -> f32 {
    match noise {
        Some(n) => lattice_value(n, m, q, 0),
        None => 1.0,
    }
}

/// `noise_dir` of the shader: channel 1 of the lattice, the direction offset (0 without one).
#[inline]
pub fn noise_dir(noise: Option<&NoiseLattice>, m: u32, q: [f32; 2]) -> f32 {
    match noise {
        Some(n) if n.channels >= 2 => lattice_value(n, m, q, 1),
        _ => 0.0,
    }
}

/// `noise_speed` of the shader: channel 2 of the lattice, the wind-speed factor (1 without one).
#[inline]
pub fn noise_speed(noise: Option<&NoiseLattice>, m: u32, q: [f32; 2]) -> f32 {
    match noise {
        Some(n) if n.channels == 3 => lattice_value(n, m, q, 2),
        _ => 1.0,
    }
}

/// The lattice's three values at q, as `noise_factor`, `noise_dir` and `noise_speed` give them
/// (1, 0, 1 where a channel is absent or the lattice is off), with the cell and weights found
/// once: the same arithmetic per channel as [`lattice_value`], so the same values to the bit.
#[inline]
pub fn noise_values(noise: Option<&NoiseLattice>, m: u32, q: [f32; 2]) -> NoiseValues {
    let Some(n) = noise else {
        return NoiseValues { factor: 1.0, dir_rad: 0.0, speed: 1.0 };
    };
    let (base, stride, nx, tx, ty) = lattice_cell(n, m, q);
    let value = |ch: u32| {
        let at = |k: u32| n.factors[k as usize];
        let b = base + ch;
        let lo = at(b) * (1.0 - tx) + at(b + stride) * tx;
        let hi = at(b + nx * stride) * (1.0 - tx) + at(b + (nx + 1) * stride) * tx;
        lo * (1.0 - ty) + hi * ty
    };
    NoiseValues {
        factor: value(0),
        dir_rad: if n.channels >= 2 { value(1) } else { 0.0 },
        speed: if n.channels == 3 { value(2) } else { 1.0 },
    }
}

/// Channels of the noise lattice at one point (see [`noise_values`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseValues {
    pub factor: f32,
    pub dir_rad: f32,
    pub speed: f32,
}

/// Index of channel 0 at the lattice cell holding q, the channel stride, the row length and the
/// bilinear weights.
#[inline]
fn lattice_cell(n: &NoiseLattice, m: u32, q: [f32; 2]) -> (u32, u32, u32, f32, f32) {
    let (nx, ny) = (n.nx, n.ny);
    let gx = ((q[0] - n.x0_m) / n.spacing_m).clamp(0.0, (nx - 1) as f32);
    let gy = ((q[1] - n.y0_m) / n.spacing_m).clamp(0.0, (ny - 1) as f32);
    let ix = (floor(gx) as u32).min(nx - 2);
    let iy = (floor(gy) as u32).min(ny - 2);
    (((m * nx * ny + iy * nx + ix) * n.channels), n.channels, nx, gx - ix as f32, gy - iy as f32)
}

/// `lattice_value` of the shader: bilinear value of member m's channel `ch` at q.
#[inline]
pub fn lattice_value(n: &NoiseLattice, m: u32, q: [f32; 2], ch: u32) -> f32 {
    let (nx, ny) = (n.nx, n.ny);
    let gx = ((q[0] - n.x0_m) / n.spacing_m).clamp(0.0, (nx - 1) as f32);
    let gy = ((q[1] - n.y0_m) / n.spacing_m).clamp(0.0, (ny - 1) as f32);
    let ix = (floor(gx) as u32).min(nx - 2);
    let iy = (floor(gy) as u32).min(ny - 2);
    let tx = gx - ix as f32;
    let ty = gy - iy as f32;
    let stride = n.channels;
    let base = (m * nx * ny + iy * nx + ix) * stride + ch;
    let at = |k: u32| n.factors[k as usize];
    let v00 = at(base);
    let v10 = at(base + stride);
    let v01 = at(base + nx * stride);
    let v11 = at(base + (nx + 1) * stride);
    let lo = v00 * (1.0 - tx) + v10 * tx;
    let hi = v01 * (1.0 - tx) + v11 * tx;
    lo * (1.0 - ty) + hi * ty
}

/// The body of `huygens_step` for one vertex: its new position.
#[inline]
pub fn huygens_vertex(
    q: [f32; 2],
    prev: [f32; 2],
    next: [f32; 2],
    m: u32,
    mp: &Member32,
    params: &StepParams32,
    grid: &FieldGrid,
    noise: Option<&NoiseLattice>,
) -> [f32; 2] {
    let f = sample_field(grid, q);

    let nv = noise_values(noise, m, q);
    let ros = (f[0] * mp.ros_factor * nv.factor).max(0.0);
    let u = (f[1] * nv.speed + mp.wind_speed_add_m_per_s).max(0.0);
    let mut s = f[2] * mp.dir_cos + f[3] * mp.dir_sin;
    let mut c = f[3] * mp.dir_cos - f[2] * mp.dir_sin;
    if params.noise_on >= 2 {
        // the lattice's local direction offset on top of the member's
        let d = nv.dir_rad;
        let (sd, cd) = (d.sin(), d.cos());
        (s, c) = (s * cd + c * sd, c * cd - s * sd);
    }

    let e = EllipseParams::new(ros, u, params.lb_max);
    let rate = spread_rate_sc(next[0] - prev[0], next[1] - prev[1], &e, s, c);
    [q[0] + params.dt_min * rate[0], q[1] + params.dt_min * rate[1]]
}

/// Step every vertex of `batch` into `out_pos` (resized to fit), in parallel over vertices.
pub fn huygens_step(
    batch: &Batch,
    members: &[Member32],
    params: &StepParams32,
    grid: &FieldGrid,
    noise: Option<&NoiseLattice>,
    out_pos: &mut Vec<[f32; 2]>,
) {
    out_pos.resize(batch.pos.len(), [0.0; 2]);
    let noise = if params.noise_on != 0 { noise } else { None };
    out_pos.par_chunks_mut(4096).enumerate().for_each(|(k, chunk)| {
        let v0 = k * 4096;
        for (j, out) in chunk.iter_mut().enumerate() {
            let v = v0 + j;
            let m = batch.vertex_member[v];
            let [ip, inx] = Batch::neighbours(&batch.offsets, m - batch.member_base, v as u32);
            *out = huygens_vertex(
                batch.pos[v],
                batch.pos[ip as usize],
                batch.pos[inx as usize],
                m,
                &members[m as usize],
                params,
                grid,
                noise,
            );
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fire::{spread_rate, EllipseParams};

    fn params(dt_min: f32) -> StepParams32 {
        StepParams32 {
            vertex_count: 0,
            dt_min,
            lb_max: 8.0,
            field_nx: 1,
            field_ny: 1,
            field_x0_m: 0.0,
            field_y0_m: 0.0,
            field_cell_m: 1.0,
            noise_nx: 2,
            noise_ny: 2,
            noise_x0_m: 0.0,
            noise_y0_m: 0.0,
            noise_spacing_m: 1.0,
            noise_on: 0,
            row_stride: 0,
            member_base: 0,
        }
    }

    /// The three channels read at once are the per-channel reads, to the bit, for lattices of
    /// one, two and three channels and points inside, on and past the lattice's edges.
    #[test]
    fn noise_values_are_the_channel_reads() {
        for channels in 1..=3u32 {
            let (nx, ny, members) = (5u32, 4u32, 3u32);
            let factors: Vec<f32> =
                (0..nx * ny * members * channels).map(|k| 0.5 + ((k * 37 % 101) as f32) / 67.0).collect();
            let n = NoiseLattice { nx, ny, x0_m: -100.0, y0_m: 50.0, spacing_m: 250.0, channels, factors };
            for m in 0..members {
                for k in 0..200 {
                    let q = [-400.0 + (k as f32) * 9.7, -100.0 + (k as f32 * 7.3) % 1200.0];
                    let v = noise_values(Some(&n), m, q);
                    assert_eq!(v.factor.to_bits(), noise_factor(Some(&n), m, q).to_bits());
                    assert_eq!(v.dir_rad.to_bits(), noise_dir(Some(&n), m, q).to_bits());
                    assert_eq!(v.speed.to_bits(), noise_speed(Some(&n), m, q).to_bits());
                }
            }
        }
        assert_eq!(noise_values(None, 0, [0.0, 0.0]), NoiseValues { factor: 1.0, dir_rad: 0.0, speed: 1.0 });
    }

    #[test]
    fn matches_the_f64_engine() {
        // The f64 engine's Richards step is the reference; f32 agrees to ~1e-5 relative.
        for &(r, u, th) in &[(10.0f64, 0.0f64, 0.3f64), (30.0, 4.0, 1.2), (80.0, 9.0, -2.0), (5.0, 30.0, 3.0)] {
            let grid = FieldGrid::uniform(r as f32, u as f32, th as f32);
            let p = params(1.0);
            let (q, prev, next) = ([3.0f32, 4.0], [5.0f32, 1.0], [1.0f32, 6.0]);
            let out = huygens_vertex(q, prev, next, 0, &Member32::IDENTITY, &p, &grid, None);
            let e = EllipseParams::new(r, u, 8.0);
            let d = spread_rate((next[0] - prev[0]) as f64, (next[1] - prev[1]) as f64, &e, th);
            let scale = r.max(1.0);
            assert!(((out[0] - q[0]) as f64 - d.x).abs() < 1e-5 * scale, "{r} {u} {th}: {out:?} vs {d:?}");
            assert!(((out[1] - q[1]) as f64 - d.y).abs() < 1e-5 * scale, "{r} {u} {th}: {out:?} vs {d:?}");
        }
    }

    #[test]
    fn member_rotation_equals_rotated_field() {
        let g0 = FieldGrid::uniform(20.0, 3.0, 0.4);
        let g1 = FieldGrid::uniform(20.0, 3.0, 0.4 + 0.25);
        let p = params(0.5);
        let rot =
            Member32 { ros_factor: 1.0, wind_speed_add_m_per_s: 0.0, dir_sin: 0.25f32.sin(), dir_cos: 0.25f32.cos() };
        let a = huygens_vertex([0.0, 0.0], [1.0, -1.0], [1.0, 1.0], 0, &rot, &p, &g0, None);
        let b = huygens_vertex([0.0, 0.0], [1.0, -1.0], [1.0, 1.0], 0, &Member32::IDENTITY, &p, &g1, None);
        assert!((a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4, "{a:?} {b:?}");
    }

    /// A 2 × 2 lattice around the origin with the same values `node` (one per channel) at every
    /// node.
    fn uniform_lattice(node: &[f32]) -> NoiseLattice {
        NoiseLattice {
            nx: 2,
            ny: 2,
            x0_m: -100.0,
            y0_m: -100.0,
            spacing_m: 200.0,
            channels: node.len() as u32,
            factors: node.iter().cycle().take(4 * node.len()).copied().collect(),
        }
    }

    #[test]
    fn direction_lattice_rotates_like_a_member_offset() {
        // a lattice whose direction channel is 0.25 rad everywhere (R factor 1) turns the wind as
        // a member offset of 0.25 rad does
        let g = FieldGrid::uniform(20.0, 3.0, 0.4);
        let mut p = params(0.5);
        let n = uniform_lattice(&[1.0, 0.25]);
        p.noise_on = 2;
        let (q, prev, next) = ([0.0, 0.0], [1.0, -1.0], [1.0, 1.0]);
        let a = huygens_vertex(q, prev, next, 0, &Member32::IDENTITY, &p, &g, Some(&n));
        let rot =
            Member32 { ros_factor: 1.0, wind_speed_add_m_per_s: 0.0, dir_sin: 0.25f32.sin(), dir_cos: 0.25f32.cos() };
        let b = huygens_vertex(q, prev, next, 0, &rot, &params(0.5), &g, None);
        assert!((a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4, "{a:?} {b:?}");
        assert_eq!(noise_dir(Some(&n), 0, [30.0, -20.0]), 0.25);
        assert_eq!(noise_factor(Some(&n), 0, [30.0, -20.0]), 1.0);
    }

    #[test]
    fn speed_lattice_scales_the_wind_as_a_faster_field() {
        // a speed channel of 1.5 everywhere, with a member offset of +1 m/s, moves the vertex as
        // a field of 1.5 × 3 + 1 = 5.5 m/s with no lattice does
        let g = FieldGrid::uniform(20.0, 3.0, 0.4);
        let mut p = params(0.5);
        let n = uniform_lattice(&[1.0, 0.0, 1.5]);
        p.noise_on = 3;
        let shift = Member32 { wind_speed_add_m_per_s: 1.0, ..Member32::IDENTITY };
        let (q, prev, next) = ([0.0, 0.0], [1.0, -1.0], [1.0, 1.0]);
        let a = huygens_vertex(q, prev, next, 0, &shift, &p, &g, Some(&n));
        let b = huygens_vertex(
            q,
            prev,
            next,
            0,
            &Member32::IDENTITY,
            &params(0.5),
            &FieldGrid::uniform(20.0, 5.5, 0.4),
            None,
        );
        assert!((a[0] - b[0]).abs() < 1e-5 && (a[1] - b[1]).abs() < 1e-5, "{a:?} {b:?}");
        let c = huygens_vertex(q, prev, next, 0, &shift, &params(0.5), &g, None);
        assert!((a[0] - c[0]).abs() > 1e-3 || (a[1] - c[1]).abs() > 1e-3, "the channel changes the step");
        assert_eq!(noise_speed(Some(&n), 0, [30.0, -20.0]), 1.5);
        assert_eq!(noise_dir(Some(&n), 0, [30.0, -20.0]), 0.0);
        assert_eq!(noise_speed(None, 0, [30.0, -20.0]), 1.0);
    }

    #[test]
    fn floor_is_f32_floor() {
        let mut r = crate::ensemble::rng::CounterRng::new(1, 2, 3);
        for _ in 0..100_000 {
            let x = ((r.uniform() - 0.5) * 2e5) as f32;
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "{x}");
        }
        for x in [0.0f32, -0.0, 1.0, -1.0, 0.5, -0.5, 2.5e9, -2.5e9, f32::MAX, f32::MIN, 1e-40, -1e-40] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        assert!(floor(f32::NAN).is_nan());
    }

    #[test]
    fn noise_is_bilinear_between_nodes() {
        let n = NoiseLattice {
            nx: 2,
            ny: 2,
            x0_m: 0.0,
            y0_m: 0.0,
            spacing_m: 10.0,
            channels: 1,
            factors: vec![1.0, 2.0, 3.0, 4.0],
        };
        assert_eq!(noise_factor(Some(&n), 0, [5.0, 5.0]), 2.5);
        assert_eq!(noise_factor(Some(&n), 0, [-5.0, 50.0]), 3.0);
        assert_eq!(noise_factor(None, 0, [5.0, 5.0]), 1.0);
    }

    #[test]
    fn field_lookup_is_nearest_cell_and_clamped() {
        let g = FieldGrid {
            nx: 2,
            ny: 2,
            x0_m: -10.0,
            y0_m: -10.0,
            cell_m: 10.0,
            cells: vec![[1.0; 4], [2.0; 4], [3.0; 4], [4.0; 4]],
        };
        assert_eq!(sample_field(&g, [-5.0, -5.0])[0], 1.0);
        assert_eq!(sample_field(&g, [5.0, -5.0])[0], 2.0);
        assert_eq!(sample_field(&g, [-5.0, 5.0])[0], 3.0);
        assert_eq!(sample_field(&g, [500.0, 500.0])[0], 4.0);
        assert_eq!(sample_field(&g, [-500.0, -500.0])[0], 1.0);
    }
}
