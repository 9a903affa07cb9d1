// One Huygens step (paper eq. 2–3, Richards' differentials) for every vertex of every member
// of a forecast ensemble, in one dispatch.
//
// Layout (struct of arrays, see src/ensemble/kernel/layout.rs, which mirrors every struct here):
//   pos[v]            vertex position, m, relative to the ensemble's local origin (f32)
//   vertex_member[v]  which member v belongs to
//   member_offsets[k] member member_base + k owns vertices member_offsets[k] .. member_offsets[k + 1]
//                     (one CCW ring); the neighbour indices of v (prev, next) follow from them
//   members[m]        per-member perturbation (R factor, wind speed offset, direction offset)
//   field[c]          input grid cell c = iy * nx + ix: (R m/min, U m/s, sin θ, cos θ)
//   noise[(m * nodes + j * noise_nx + i) * ch + c]   per-member values at the nodes of a coarse
//                     lattice, bilinear: c = 0 the R factor (spatially correlated perturbation);
//                     with noise_on = 2 (ch = 2) also c = 1, a wind-direction offset (rad)
// Output: out_pos[v] = pos[v] + Δt · (X, Y), Δt in minutes.
//
// The CPU mirror is src/ensemble/kernel/cpu.rs (with fire::ellipse and fire::richards at f32):
// same operations in the same order, f32.

struct Params {
    vertex_count: u32,
    dt_min: f32,
    lb_max: f32,
    field_nx: u32,
    field_ny: u32,
    field_x0_m: f32,
    field_y0_m: f32,
    field_cell_m: f32,
    noise_nx: u32,
    noise_ny: u32,
    noise_x0_m: f32,
    noise_y0_m: f32,
    noise_spacing_m: f32,
    noise_on: u32,
    row_stride: u32,
    // vertex_member holds global member indices; member_offsets starts at this member
    member_base: u32,
}

struct Member {
    ros_factor: f32,
    wind_speed_add_m_per_s: f32,
    dir_sin: f32,
    dir_cos: f32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> member_offsets: array<u32>;
@group(0) @binding(3) var<storage, read> vertex_member: array<u32>;
@group(0) @binding(4) var<storage, read> members: array<Member>;
@group(0) @binding(5) var<storage, read> field: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> noise: array<f32>;
@group(0) @binding(7) var<storage, read_write> out_pos: array<vec2<f32>>;

// Nearest input cell; points outside the grid read the nearest edge cell.
fn sample_field(q: vec2<f32>) -> vec4<f32> {
    let fx = floor((q.x - params.field_x0_m) / params.field_cell_m);
    let fy = floor((q.y - params.field_y0_m) / params.field_cell_m);
    let ix = u32(clamp(fx, 0.0, f32(params.field_nx - 1u)));
    let iy = u32(clamp(fy, 0.0, f32(params.field_ny - 1u)));
    return field[iy * params.field_nx + ix];
}

// Bilinear R factor of member m at q (1 when the correlated noise is off).
fn noise_factor(m: u32, q: vec2<f32>) -> f32 {
    if (params.noise_on == 0u) {
        return 1.0;
    }
    return lattice_value(m, q, 0u);
}

// Bilinear wind-direction offset of member m at q (0 unless noise_on = 2).
fn noise_dir(m: u32, q: vec2<f32>) -> f32 {
    if (params.noise_on != 2u) {
        return 0.0;
    }
    return lattice_value(m, q, 1u);
}

// Bilinear value of channel ch of member m's lattice at q.
fn lattice_value(m: u32, q: vec2<f32>, ch: u32) -> f32 {
    let nx = params.noise_nx;
    let ny = params.noise_ny;
    let gx = clamp((q.x - params.noise_x0_m) / params.noise_spacing_m, 0.0, f32(nx - 1u));
    let gy = clamp((q.y - params.noise_y0_m) / params.noise_spacing_m, 0.0, f32(ny - 1u));
    let ix = min(u32(floor(gx)), nx - 2u);
    let iy = min(u32(floor(gy)), ny - 2u);
    let tx = gx - f32(ix);
    let ty = gy - f32(iy);
    let stride = select(1u, 2u, params.noise_on == 2u);
    let base = (m * nx * ny + iy * nx + ix) * stride + ch;
    let v00 = noise[base];
    let v10 = noise[base + stride];
    let v01 = noise[base + nx * stride];
    let v11 = noise[base + (nx + 1u) * stride];
    let lo = v00 * (1.0 - tx) + v10 * tx;
    let hi = v01 * (1.0 - tx) + v11 * tx;
    return lo * (1.0 - ty) + hi * ty;
}

@compute @workgroup_size(256)
fn huygens_step(@builtin(global_invocation_id) gid: vec3<u32>) {
    // 2-D dispatch when the vertex count needs more than 65535 workgroups in x.
    let v = gid.y * params.row_stride + gid.x;
    if (v >= params.vertex_count) {
        return;
    }
    let m = vertex_member[v];
    let first = member_offsets[m - params.member_base];
    let end = member_offsets[m - params.member_base + 1u];
    // ring neighbours (u32 arithmetic wraps; the unused branch of select is harmless)
    let ip = select(v - 1u, end - 1u, v == first);
    let inx = select(v + 1u, first, v + 1u == end);
    let q = pos[v];
    let prev = pos[ip];
    let next = pos[inx];
    let mp = members[m];
    let f = sample_field(q);

    // Perturbed inputs: R scaled, U shifted (≥ 0), θ rotated by the member's offset.
    let ros = max(f.x * mp.ros_factor * noise_factor(m, q), 0.0);
    let u = max(f.y + mp.wind_speed_add_m_per_s, 0.0);
    var s = f.z * mp.dir_cos + f.w * mp.dir_sin;
    var c = f.w * mp.dir_cos - f.z * mp.dir_sin;
    if (params.noise_on == 2u) {
        // the lattice's local direction offset on top of the member's
        let d = noise_dir(m, q);
        let sd = sin(d);
        let cd = cos(d);
        let s2 = s * cd + c * sd;
        let c2 = c * cd - s * sd;
        s = s2;
        c = c2;
    }

    // Ellipse (Anderson LB, as in FARSITE). HB = (LB + √(LB²−1))², the same as
    // (LB + r)/(LB − r) since (LB − r)(LB + r) = 1, without the cancellation in LB − r.
    let lb_raw = 0.936 * exp(0.2566 * u) + 0.461 * exp(-0.1548 * u) - 0.397;
    let lb = clamp(lb_raw, 1.0, max(params.lb_max, 1.0));
    let r = sqrt(max(lb * lb - 1.0, 0.0));
    let hb = (lb + r) * (lb + r);
    let back = ros / hb;
    let b = 0.5 * (ros + back);
    let a = b / lb;
    let cc = b - back;

    // Richards' eq. (3).
    let xs = next.x - prev.x;
    let ys = next.y - prev.y;
    let a2 = a * a;
    let b2 = b * b;
    let p = xs * s + ys * c;
    let qq = xs * c - ys * s;
    let d2 = b2 * qq * qq + a2 * p * p;
    var rate = vec2<f32>(0.0, 0.0);
    if (d2 > 0.0) {
        let inv_d = 1.0 / sqrt(d2);
        rate = vec2<f32>((a2 * c * p - b2 * s * qq) * inv_d + cc * s, (-a2 * s * p - b2 * c * qq) * inv_d + cc * c);
    }
    out_pos[v] = q + params.dt_min * rate;
}
