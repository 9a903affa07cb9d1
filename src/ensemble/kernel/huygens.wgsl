// One Huygens step (paper eq. 2–3, Richards' differentials) for every vertex of every member
// of a forecast ensemble, in one dispatch.
//
// Layout (struct of arrays, see src/ensemble/kernel/layout.rs, which mirrors every struct here;
// the structs of the landscape entry point at the end of this file: kernel/land.rs):
//   pos[v]            vertex position, m, relative to the ensemble's local origin (f32)
//   vertex_member[v]  which member v belongs to
//   member_offsets[k] member member_base + k owns vertices member_offsets[k] .. member_offsets[k + 1]
//                     (one CCW ring); the neighbour indices of v (prev, next) follow from them
//   members[m]        per-member perturbation (R factor, wind speed offset, direction offset)
//   field[c]          input grid cell c = iy * nx + ix: (R m/min, U m/s, sin θ, cos θ)
//   noise[(m * nodes + j * noise_nx + i) * ch + c]   per-member values at the nodes of a coarse
//                     lattice, bilinear: c = 0 the R factor (spatially correlated perturbation);
//                     with noise_on = 2 (ch = 2) also c = 1, a wind-direction offset (rad); with
//                     noise_on = 3 (ch = 3) also c = 2, a wind-speed factor (the assimilating
//                     ensemble's local errors of the historical wind)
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

// Bilinear wind-direction offset of member m at q (0 unless noise_on ≥ 2).
fn noise_dir(m: u32, q: vec2<f32>) -> f32 {
    if (params.noise_on < 2u) {
        return 0.0;
    }
    return lattice_value(m, q, 1u);
}

// Bilinear wind-speed factor of member m at q (1 unless noise_on = 3).
fn noise_speed(m: u32, q: vec2<f32>) -> f32 {
    if (params.noise_on != 3u) {
        return 1.0;
    }
    return lattice_value(m, q, 2u);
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
    // one value per channel per node: noise_on channels (this is only called with noise_on ≥ 1)
    let stride = params.noise_on;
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

    // Perturbed inputs: R scaled, U scaled by the lattice then shifted (≥ 0), θ rotated by the
    // member's offset.
    let ros = max(f.x * mp.ros_factor * noise_factor(m, q), 0.0);
    let u = max(f.y * noise_speed(m, q) + mp.wind_speed_add_m_per_s, 0.0);
    var s = f.z * mp.dir_cos + f.w * mp.dir_sin;
    var c = f.w * mp.dir_cos - f.z * mp.dir_sin;
    if (params.noise_on >= 2u) {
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

// ---------------------------------------------------------------------------------------------
// Landscape surface fire: entry point `huygens_landscape`.
//
// The same step, but R, the direction of maximum spread and the length-to-breadth ratio come
// from Rothermel's surface fire model (src/behave/surface.rs) evaluated per vertex, for the
// member's fuel moistures, from the fuel model and terrain of the landscape cell the vertex
// stands in. The wind (20-ft or midflame speed, direction) still comes from `field` (its R
// channel is unused here) with the member's speed offset and rotation; the lattice's R factor
// scales the head rate, its direction channel turns the wind. Wind and slope combine as vectors;
// on a slope the ellipse lies on the slope plane and its horizontal projection moves the vertex
// (src/fire/terrain.rs). Where the cell has a stand (cbd > 0), crown fire is on and the head fire
// is intense enough to light the crowns (Van Wagner), a vertex whose own surface rate of travel
// reaches the initiation rate moves at the passive or active crown rate (Rothermel 1991 with
// Scott & Reinhardt 2001, or Cruz et al. 2005) with the crown fire's length-to-breadth ratio; the
// others keep the surface fire's (src/behave/crown.rs, LandscapeFire::ground_ellipse, CrownEllipse).
//
// A separate entry point (not a mode switch in Params) so the paper-fields entry above and its
// bind group stay exactly as they were. Its CPU mirror is src/ensemble/kernel/land.rs.
//   land                 grid of the landscape (row 0 south here, unlike the landscape files)
//   fuel_table[k]        one row per fuel model present (Rothermel's units: lb/ft², 1/ft, Btu/lb, ft)
//   land_cells[c]        c = iy * land_nx + ix: fuel row (NO_FUEL: cannot burn), WAF, slope, upslope,
//                        the stand (crown WAF, base height, bulk density; cbd 0: no stand)
//   member_moisture[k]   the members' fuel moistures (fractions), land.moisture_groups sets each
//   member_bed_rows[k]   with land.fuel_swaps: each member's bed row for every fuel row (one
//                        placeholder otherwise)

const NO_FUEL: u32 = 0xffffffffu;

struct LandParams {
    land_nx: u32,
    land_ny: u32,
    land_x0_m: f32,
    land_y0_m: f32,
    land_cell_m: f32,
    // 1: cap the effective wind at 0.9 I_R (BehavePlus's default)
    wind_limit: u32,
    // 1: on a slope, LB from the vector sum of midflame and slope-equivalent winds (FARSITE);
    // 0: from the effective wind (BehavePlus)
    farsite_lb: u32,
    // 0: surface fire only; 1: Scott & Reinhardt; 2: Cruz et al.
    crown_method: u32,
    // row of fuel model 10 in fuel_table (Rothermel's crown rate)
    fm10_row: u32,
    foliar_moisture_pct: f32,
    // 1: the field's wind is midflame (the crown's 20-ft wind is midflame / crown_waf)
    wind_is_midflame: u32,
    // 1: the crown fire as FARSITE's: its rate with the slope as a vector, its LB from half the
    // 20-ft wind and fuel model 10's slope-equivalent wind as vectors; 0: Behave's (flat-ground
    // rate, Rothermel 1991's LB 1 + 0.125 U20)
    crown_farsite: u32,
    // moisture sets per member (≥ 1): member m's set for row r is
    // member_moisture[m * moisture_groups + r.moisture_group]
    moisture_groups: u32,
    // 1: the lattice's first channel scales each vertex's moistures (in steps of
    // LOCAL_MOISTURE_STEP in ln), not its rate
    local_moisture: u32,
    // 1: member m burns the cells of row r with row member_bed_rows[m * rows + r]'s fuel bed
    // (at r's moistures): fuel-map error (src/ensemble/fuel_swap.rs)
    fuel_swaps: u32,
    land_pad2: u32,
}

struct FuelRow {
    load_1h_lb_ft2: f32,
    load_10h_lb_ft2: f32,
    load_100h_lb_ft2: f32,
    load_herb_lb_ft2: f32,
    load_woody_lb_ft2: f32,
    sav_1h_per_ft: f32,
    sav_herb_per_ft: f32,
    sav_woody_per_ft: f32,
    heat_dead_btu_lb: f32,
    heat_live_btu_lb: f32,
    depth_ft: f32,
    mx_dead: f32,
    dynamic: u32,
    // this model's moistures / the default set, per class (.fms moistures per fuel model)
    ratio_1h: f32,
    ratio_10h: f32,
    ratio_100h: f32,
    ratio_herb: f32,
    ratio_woody: f32,
    // which of its member's moisture sets this row's cells burn at
    moisture_group: u32,
    // the unsheltered WAF of this model's depth: an open cell's (marked by a negative WAF) for
    // a member that burns it as this model (land.fuel_swaps)
    waf_unsheltered: f32,
}

struct LandCell {
    fuel_row: u32,
    waf: f32,
    slope_tan: f32,
    upslope_sin: f32,
    upslope_cos: f32,
    crown_waf: f32,
    cbh_m: f32,
    cbd_kg_per_m3: f32,
}

struct MemberMoisture {
    m1h: f32,
    m10h: f32,
    m100h: f32,
    herb: f32,
    woody: f32,
    moisture_pad0: f32,
    moisture_pad1: f32,
    moisture_pad2: f32,
}

@group(0) @binding(8) var<uniform> land: LandParams;
@group(0) @binding(9) var<storage, read> fuel_table: array<FuelRow>;
@group(0) @binding(10) var<storage, read> land_cells: array<LandCell>;
@group(0) @binding(11) var<storage, read> member_moisture: array<MemberMoisture>;
@group(0) @binding(12) var<storage, read> member_bed_rows: array<u32>;

struct Particle {
    load: f32,
    sav: f32,
    moisture: f32,
    heat: f32,
}

struct Category {
    area: f32,
    sav: f32,
    moisture: f32,
    heat: f32,
    net_load: f32,
    heat_sink: f32,
}

// What depends on the fuel and moistures only (SurfaceFuelbed), ft/min and Btu.
struct Bed {
    ros0: f32,
    wind_coef: f32,
    wind_b: f32,
    slope_coef: f32,
    wind_limit: f32,
    // heat per unit area I_R 384 / σ, Btu/ft²
    hpa: f32,
}

// Albini's size classes by SAV (1/ft).
fn size_class(sav: f32) -> u32 {
    if (sav >= 1200.0) {
        return 0u;
    }
    if (sav >= 192.0) {
        return 1u;
    }
    if (sav >= 96.0) {
        return 2u;
    }
    if (sav >= 48.0) {
        return 3u;
    }
    if (sav >= 16.0) {
        return 4u;
    }
    return 5u;
}

fn moisture_damping(moisture: f32, extinction: f32) -> f32 {
    if (extinction <= 0.0) {
        return 0.0;
    }
    let r = moisture / extinction;
    if (r >= 1.0) {
        return 0.0;
    }
    return clamp(1.0 - 2.59 * r + 5.11 * r * r - 3.52 * r * r * r, 0.0, 1.0);
}

// Surface-area-weighted sums of up to four particles (unused slots have zero load).
fn category(p_in: array<Particle, 4>) -> Category {
    var p = p_in;
    var cat = Category(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    var area = 0.0;
    for (var i = 0u; i < 4u; i++) {
        area += p[i].sav * p[i].load / 32.0;
    }
    if (area <= 0.0) {
        return cat;
    }
    var cf = array<f32, 6>(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (var i = 0u; i < 4u; i++) {
        let k = size_class(p[i].sav);
        cf[k] += p[i].sav * p[i].load / 32.0 / area;
    }
    cat.area = area;
    for (var i = 0u; i < 4u; i++) {
        let f = p[i].sav * p[i].load / 32.0 / area;
        cat.sav += f * p[i].sav;
        cat.moisture += f * p[i].moisture;
        cat.heat += f * p[i].heat;
        cat.net_load += cf[size_class(p[i].sav)] * p[i].load * 0.9445;
        if (p[i].sav > 0.0) {
            cat.heat_sink += f * exp(-138.0 / p[i].sav) * (250.0 + 1116.0 * p[i].moisture);
        }
    }
    return cat;
}

fn fine_load(p: Particle, k: f32) -> f32 {
    if (p.sav > 0.0) {
        return p.load * exp(-k / p.sav);
    }
    return 0.0;
}

// Live moisture of extinction (fraction; 0 without live fuel).
fn live_extinction(dead_in: array<Particle, 4>, live_in: array<Particle, 4>, mx_dead: f32) -> f32 {
    var dead = dead_in;
    var live = live_in;
    var dead_fine = 0.0;
    var dead_fine_m = 0.0;
    var live_fine = 0.0;
    for (var i = 0u; i < 4u; i++) {
        let fd = fine_load(dead[i], 138.0);
        dead_fine += fd;
        dead_fine_m += fd * dead[i].moisture;
        live_fine += fine_load(live[i], 500.0);
    }
    if (live_fine <= 0.0) {
        return 0.0;
    }
    var fdm = 0.0;
    if (dead_fine > 0.0) {
        fdm = dead_fine_m / dead_fine;
    }
    let w = dead_fine / live_fine;
    return max(2.9 * w * (1.0 - fdm / mx_dead) - 0.226, mx_dead);
}

// land.rs LOCAL_MOISTURE_STEP and LOCAL_MOISTURE_MAX_STEPS
const LOCAL_MOISTURE_STEP: f32 = 0.02;
const LOCAL_MOISTURE_MAX_STEPS: f32 = 60.0;

// The multiplier of a local moisture factor: exp(k · step), k the nearest whole number to
// ln(factor) / step, |k| ≤ the maximum (land.rs local_moisture_steps / _multiplier).
fn local_moisture_multiplier(factor: f32) -> f32 {
    var k = floor(log(factor) / LOCAL_MOISTURE_STEP + 0.5);
    if (k != k) {
        k = 0.0;
    }
    k = clamp(k, -LOCAL_MOISTURE_MAX_STEPS, LOCAL_MOISTURE_MAX_STEPS);
    return exp(f32(i32(k)) * LOCAL_MOISTURE_STEP);
}

// Moistures times a local multiplier (land.rs FuelRow32::cell_moisture_scaled).
fn scaled_moisture(mo: MemberMoisture, by: f32) -> MemberMoisture {
    if (by == 1.0) {
        return mo;
    }
    var out = mo;
    out.m1h = mo.m1h * by;
    out.m10h = mo.m10h * by;
    out.m100h = mo.m100h * by;
    out.herb = mo.herb * by;
    out.woody = mo.woody * by;
    return out;
}

// Rothermel's fuel bed for one fuel row at one member's moistures (zero ros0: does not burn).
// a member's moistures in the cells of fuel row `row`
fn cell_moisture(row: FuelRow, mo: MemberMoisture) -> MemberMoisture {
    var out = mo;
    out.m1h = mo.m1h * row.ratio_1h;
    out.m10h = mo.m10h * row.ratio_10h;
    out.m100h = mo.m100h * row.ratio_100h;
    out.herb = mo.herb * row.ratio_herb;
    out.woody = mo.woody * row.ratio_woody;
    return out;
}

fn fuel_bed(row: FuelRow, mo: MemberMoisture) -> Bed {
    var bed = Bed(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    var cured = 0.0;
    if (row.dynamic != 0u) {
        if (mo.herb < 0.30) {
            cured = 1.0;
        } else if (mo.herb <= 1.20) {
            cured = 1.333 - 1.11 * mo.herb;
        }
    }
    let hd = row.heat_dead_btu_lb;
    let hl = row.heat_live_btu_lb;
    let dead = array<Particle, 4>(
        Particle(row.load_1h_lb_ft2, row.sav_1h_per_ft, mo.m1h, hd),
        Particle(row.load_10h_lb_ft2, 109.0, mo.m10h, hd),
        Particle(row.load_100h_lb_ft2, 30.0, mo.m100h, hd),
        Particle(row.load_herb_lb_ft2 * cured, row.sav_herb_per_ft, mo.m1h, hd),
    );
    let live = array<Particle, 4>(
        Particle(row.load_herb_lb_ft2 * (1.0 - cured), row.sav_herb_per_ft, mo.herb, hl),
        Particle(row.load_woody_lb_ft2, row.sav_woody_per_ft, mo.woody, hl),
        Particle(0.0, 0.0, 0.0, 0.0),
        Particle(0.0, 0.0, 0.0, 0.0),
    );
    let total_load = dead[0].load + dead[1].load + dead[2].load + dead[3].load + live[0].load + live[1].load;
    if (total_load <= 0.0 || row.depth_ft <= 0.0) {
        return bed;
    }
    let d = category(dead);
    let l = category(live);
    let total_area = d.area + l.area;
    let fd = d.area / total_area;
    let fl = l.area / total_area;
    let sigma = fd * d.sav + fl * l.sav;
    let bulk = total_load / row.depth_ft;
    let beta = bulk / 32.0;
    let beta_op = 3.348 * pow(sigma, -0.8189);
    let rel = beta / beta_op;
    let s15 = pow(sigma, 1.5);
    let gamma_max = s15 / (495.0 + 0.0594 * s15);
    let a = 133.0 * pow(sigma, -0.7913);
    let gamma = gamma_max * pow(rel, a) * exp(a * (1.0 - rel));
    let mx_live = live_extinction(dead, live, row.mx_dead);
    // η_s = min(0.174 · 0.01^−0.19, 1)
    let eta_s = 0.41739693;
    let eta_dead = moisture_damping(d.moisture, row.mx_dead);
    var eta_live = 0.0;
    if (l.area > 0.0) {
        eta_live = moisture_damping(l.moisture, mx_live);
    }
    let ir = gamma * eta_s * (d.net_load * d.heat * eta_dead + l.net_load * l.heat * eta_live);
    let xi = exp((0.792 + 0.681 * sqrt(sigma)) * (beta + 0.1)) / (192.0 + 0.2595 * sigma);
    let heat_sink = bulk * (fd * d.heat_sink + fl * l.heat_sink);
    if (heat_sink > 0.0) {
        bed.ros0 = ir * xi / heat_sink;
    }
    let cw = 7.47 * exp(-0.133 * pow(sigma, 0.55));
    let e = 0.715 * exp(-3.59e-4 * sigma);
    bed.wind_coef = cw * pow(rel, -e);
    bed.wind_b = 0.02526 * pow(sigma, 0.54);
    bed.slope_coef = 5.275 * pow(beta, -0.3);
    bed.wind_limit = 0.9 * ir;
    bed.hpa = ir * 384.0 / sigma;
    return bed;
}

fn wind_factor(bed: Bed, u_ft_min: f32) -> f32 {
    if (u_ft_min > 0.0) {
        return bed.wind_coef * pow(u_ft_min, bed.wind_b);
    }
    return 0.0;
}

// Midflame wind (ft/min) whose wind factor alone is phi.
fn wind_for_factor(bed: Bed, phi: f32) -> f32 {
    if (phi > 0.0 && bed.wind_coef > 0.0) {
        return pow(phi / bed.wind_coef, 1.0 / bed.wind_b);
    }
    return 0.0;
}

fn length_to_breadth(u: f32) -> f32 {
    let lb_raw = 0.936 * exp(0.2566 * u) + 0.461 * exp(-0.1548 * u) - 0.397;
    return clamp(lb_raw, 1.0, max(params.lb_max, 1.0));
}

// Head rate (m/min), head direction (sin, cos of the map azimuth) and length-to-breadth ratio.
struct SurfaceFire {
    ros_m_min: f32,
    head: vec2<f32>,
    lb: f32,
}

// SurfaceFuelbed::spread: wind (midflame, m/s, toward the unit vector w) and slope (tan, upslope
// unit vector up) rate increments added as vectors, the wind limit, the LB of the cell.
fn surface_fire(bed: Bed, mid_m_s: f32, w: vec2<f32>, slope_tan: f32, up: vec2<f32>) -> SurfaceFire {
    let u = max(mid_m_s, 0.0) * 196.85039; // m/s → ft/min (60 / 0.3048)
    let r0 = bed.ros0;
    let slope_phi = bed.slope_coef * slope_tan * slope_tan;
    let slope_rate = r0 * slope_phi;
    let wind_rate = r0 * wind_factor(bed, u);
    let vx = slope_rate * up.x + wind_rate * w.x;
    let vy = slope_rate * up.y + wind_rate * w.y;
    let vector_rate = sqrt(vx * vx + vy * vy);
    var head_dir = up;
    if (vector_rate > 1e-12) {
        head_dir = vec2<f32>(vx / vector_rate, vy / vector_rate);
    }
    var head = r0 + vector_rate;
    var eff = 0.0;
    if (r0 > 0.0) {
        eff = wind_for_factor(bed, vector_rate / r0);
    }
    if (land.wind_limit != 0u && eff > bed.wind_limit) {
        eff = bed.wind_limit;
        head = r0 * (1.0 + wind_factor(bed, eff));
    }
    var lb_wind = eff;
    if (land.farsite_lb != 0u && slope_tan > 0.0) {
        let us = wind_for_factor(bed, slope_phi);
        let cos_t = w.x * up.x + w.y * up.y;
        lb_wind = sqrt(max(u * u + us * us + 2.0 * u * us * cos_t, 0.0));
    }
    let lb = length_to_breadth(lb_wind * 0.00508); // ft/min → m/s (0.3048 / 60)
    return SurfaceFire(head * 0.3048, head_dir, lb);
}

const CROWN_OFF: u32 = 0u;
const CROWN_CRUZ: u32 = 2u;
const CROWN_FINNEY: u32 = 3u;

// The crown fire of a cell with a stand whose head fire lights the crowns: its head rate (m/min),
// length-to-breadth ratio and the surface rate of travel (m/min) from which a vertex moves with
// it; a head rate of 0 where the head fire stays a surface fire (crown_ground of
// src/ensemble/kernel/land.rs; src/behave/crown.rs in f64).
fn crown_ground(bed: Bed, fire: SurfaceFire, w: vec2<f32>, cell: LandCell, wind_20ft: f32,
                mo: MemberMoisture) -> vec3<f32> {
    let rs = fire.ros_m_min;
    let none = vec3<f32>(0.0, 1.0, 0.0);
    let cbd = cell.cbd_kg_per_m3;
    if (land.crown_method == CROWN_OFF || !(cbd > 0.0) || !(rs > 0.0)) {
        return none;
    }
    // Van Wagner: the surface intensity that lights the crowns, kW/m
    let x0 = 0.010 * cell.cbh_m * (460.0 + 25.9 * land.foliar_moisture_pct);
    var i0 = 0.0;
    if (x0 > 0.0) {
        i0 = pow(x0, 1.5);
    }
    let hpa = bed.hpa * 11.356539; // Btu/ft² → kJ/m²
    if (!(hpa * rs / 60.0 >= i0)) {
        return none;
    }
    let r_init = 60.0 * i0 / hpa;
    let r_active = 3.0 / cbd;
    // fuel model 10's bed, where Rothermel's crown rate or FARSITE's crown ratio on a slope needs it
    var b10: Bed;
    if (land.crown_method != CROWN_CRUZ || (land.crown_farsite != 0u && cell.slope_tan > 0.0)) {
        b10 = fuel_bed(fuel_table[land.fm10_row], mo);
    }
    var final_ros = rs;
    // Finney's passive crown fire spreads as the surface fire: its ellipse is the surface one
    var spreads_as_surface = false;
    if (land.crown_method == CROWN_CRUZ) {
        let u10 = 1.15 * max(wind_20ft, 0.0) * 3.6;
        var wind_term = 0.0;
        if (u10 > 0.0) {
            wind_term = pow(u10, 0.9);
        }
        let r_ca = 11.02 * wind_term * pow(cbd, 0.19) * exp(-0.17 * (mo.m1h * 100.0));
        let cac = r_ca / r_active;
        if (cac >= 1.0) {
            final_ros = max(r_ca, rs);
        } else {
            final_ros = max(r_ca * exp(-cac), rs);
        }
    } else {
        // Rothermel 1991: 3.34 × fuel model 10's rate at 0.4 × the 20-ft wind, on flat ground
        // (Behave) or with the slope as a vector (FARSITE)
        var crown_slope = 0.0;
        var crown_up = w;
        if (land.crown_farsite != 0u) {
            crown_slope = cell.slope_tan;
            crown_up = vec2<f32>(cell.upslope_sin, cell.upslope_cos);
        }
        let r_ca = 3.34 * surface_fire(b10, 0.4 * wind_20ft, w, crown_slope, crown_up).ros_m_min;
        if (land.crown_method == CROWN_FINNEY) {
            // Van Wagner's CFB from the surface rate, 0.9 at 90 % of the way to active crowning
            var cfb = 1.0;
            if (r_active > r_init) {
                let a = 2.3025851 / (0.9 * (r_active - r_init));
                cfb = clamp(1.0 - exp(-a * (rs - r_init)), 0.0, 1.0);
            }
            let blended = rs + cfb * (r_ca - rs);
            if (blended < r_active) {
                spreads_as_surface = true;
            } else if (land.crown_farsite != 0u) {
                // FARSITE moves an active crowning vertex at the full crown rate
                final_ros = max(r_ca, rs);
            } else {
                final_ros = max(blended, rs);
            }
        } else if (land.crown_farsite != 0u) {
            // FARSITE moves a crowning vertex at the full crown rate, passive or active
            final_ros = max(r_ca, rs);
        } else if (r_ca >= r_active) {
            final_ros = max(r_ca, rs);
        } else {
            // passive: CFB from R'_SA, the surface rate at the crowning-index wind
            let r10_0 = b10.ros0 * 0.3048;
            var cfb = 0.0;
            if (r10_0 > 0.0) {
                let phi = max(r_active / (3.34 * r10_0) - 1.0, 0.0);
                let ci_m_s = wind_for_factor(b10, phi) * 0.00508 / 0.4;
                let up = vec2<f32>(cell.upslope_sin, cell.upslope_cos);
                let r_sa = surface_fire(bed, ci_m_s * cell.crown_waf, w, cell.slope_tan, up).ros_m_min;
                if (r_sa > r_init) {
                    cfb = clamp((rs - r_init) / (r_sa - r_init), 0.0, 1.0);
                } else {
                    cfb = 1.0;
                }
            }
            final_ros = rs + cfb * (r_ca - rs);
        }
    }
    var lb_crown = 1.0;
    if (land.crown_farsite != 0u) {
        // FARSITE: half the 20-ft wind (ft/min) and fuel model 10's slope-equivalent wind as vectors
        let u = 0.5 * max(wind_20ft, 0.0) * 196.85039;
        var us = 0.0;
        if (cell.slope_tan > 0.0) {
            us = wind_for_factor(b10, b10.slope_coef * cell.slope_tan * cell.slope_tan);
        }
        let cos_t = w.x * cell.upslope_sin + w.y * cell.upslope_cos;
        lb_crown = length_to_breadth(sqrt(max(u * u + us * us + 2.0 * u * us * cos_t, 0.0)) * 0.00508);
    } else {
        lb_crown = clamp(1.0 + 0.125 * (max(wind_20ft, 0.0) * 2.2369363), 1.0, max(params.lb_max, 1.0));
    }
    if (spreads_as_surface) {
        return vec3<f32>(rs, fire.lb, r_init);
    }
    return vec3<f32>(max(final_ros, rs), max(lb_crown, fire.lb), r_init);
}

// EllipseParams::from_head_and_lb: (a, b, cc) of a head rate and length-to-breadth ratio.
fn ellipse_of(ros: f32, lb: f32) -> vec3<f32> {
    let r = sqrt(max(lb * lb - 1.0, 0.0));
    let hb = (lb + r) * (lb + r);
    let back = ros / hb;
    let b = 0.5 * (ros + back);
    return vec3<f32>(b / lb, b, b - back);
}

// The surface ellipse's rate, or the crown fire's where the surface rate of travel reaches the
// crown's initiation rate (GroundEllipse::spread_rate); `crown` as crown_ground returns it, its
// head rate already scaled like `ros`.
fn rate_with_crown(ros: f32, lb: f32, crown: vec3<f32>, hs: f32, hc: f32, xs: f32, ys: f32) -> vec2<f32> {
    let e = ellipse_of(ros, lb);
    let rate = richards_rate(e.x, e.y, e.z, hs, hc, xs, ys);
    if (crown.x > 0.0 && length(rate) >= crown.z) {
        let k = ellipse_of(crown.x, crown.y);
        return richards_rate(k.x, k.y, k.z, hs, hc, xs, ys);
    }
    return rate;
}

// Richards' eq. (3) for the ellipse (a, b, cc) heading (s, c) and chord (xs, ys); the paper
// entry point has the same lines inline.
fn richards_rate(a: f32, b: f32, cc: f32, s: f32, c: f32, xs: f32, ys: f32) -> vec2<f32> {
    let a2 = a * a;
    let b2 = b * b;
    let p = xs * s + ys * c;
    let qq = xs * c - ys * s;
    let d2 = b2 * qq * qq + a2 * p * p;
    if (d2 > 0.0) {
        let inv_d = 1.0 / sqrt(d2);
        return vec2<f32>((a2 * c * p - b2 * s * qq) * inv_d + cc * s, (-a2 * s * p - b2 * c * qq) * inv_d + cc * c);
    }
    return vec2<f32>(0.0, 0.0);
}

@compute @workgroup_size(256)
fn huygens_landscape(@builtin(global_invocation_id) gid: vec3<u32>) {
    let v = gid.y * params.row_stride + gid.x;
    if (v >= params.vertex_count) {
        return;
    }
    let m = vertex_member[v];
    let first = member_offsets[m - params.member_base];
    let end = member_offsets[m - params.member_base + 1u];
    let ip = select(v - 1u, end - 1u, v == first);
    let inx = select(v + 1u, first, v + 1u == end);
    let q = pos[v];
    let prev = pos[ip];
    let next = pos[inx];
    out_pos[v] = q;

    // the landscape cell the vertex stands in; outside the landscape nothing spreads
    let fx = floor((q.x - land.land_x0_m) / land.land_cell_m);
    let fy = floor((q.y - land.land_y0_m) / land.land_cell_m);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < f32(land.land_nx) && fy < f32(land.land_ny))) {
        return;
    }
    let cell = land_cells[u32(fy) * land.land_nx + u32(fx)];
    if (cell.fuel_row == NO_FUEL) {
        return;
    }
    let row = fuel_table[cell.fuel_row];
    // the member's local factor: on the moistures (then not on the rate) or on the rate
    var local = noise_factor(m, q);
    var by = 1.0;
    if (land.local_moisture != 0u) {
        by = local_moisture_multiplier(local);
        local = 1.0;
    }
    let mo = scaled_moisture(cell_moisture(row, member_moisture[m * land.moisture_groups + row.moisture_group]), by);
    // the member's fuel bed here: the mapped model's, or with fuel swaps the one it burns as
    var bed_row = cell.fuel_row;
    if (land.fuel_swaps != 0u) {
        bed_row = member_bed_rows[m * arrayLength(&fuel_table) + cell.fuel_row];
    }
    let bed = fuel_bed(fuel_table[bed_row], mo);
    if (!(bed.ros0 > 0.0)) {
        return;
    }

    // the member's wind: speed scaled and shifted (≥ 0), direction rotated as in the paper entry
    // point
    let mp = members[m];
    let f = sample_field(q);
    let u = max(f.y * noise_speed(m, q) + mp.wind_speed_add_m_per_s, 0.0);
    var s = f.z * mp.dir_cos + f.w * mp.dir_sin;
    var c = f.w * mp.dir_cos - f.z * mp.dir_sin;
    if (params.noise_on >= 2u) {
        let d = noise_dir(m, q);
        let sd = sin(d);
        let cd = cos(d);
        let s2 = s * cd + c * sd;
        let c2 = c * cd - s * sd;
        s = s2;
        c = c2;
    }
    let up = vec2<f32>(cell.upslope_sin, cell.upslope_cos);
    var waf = cell.waf;
    if (land.fuel_swaps != 0u && waf < 0.0) {
        waf = fuel_table[bed_row].waf_unsheltered;
    }
    let mid = u * waf;
    let fire = surface_fire(bed, mid, vec2<f32>(s, c), cell.slope_tan, up);
    var crown = vec3<f32>(0.0, 1.0, 0.0);
    if (cell.cbd_kg_per_m3 > 0.0) {
        var wind_20ft = u;
        if (land.wind_is_midflame != 0u) {
            wind_20ft = 0.0;
            if (cell.crown_waf > 0.0) {
                wind_20ft = mid / cell.crown_waf;
            }
        }
        crown = crown_ground(bed, fire, vec2<f32>(s, c), cell, wind_20ft, mo);
    }
    let scale = mp.ros_factor * local;
    let ros = max(fire.ros_m_min * scale, 0.0);
    if (!(ros > 0.0)) {
        return;
    }
    crown.x = max(crown.x * scale, 0.0);

    var xs = next.x - prev.x;
    var ys = next.y - prev.y;
    var hs = fire.head.x;
    var hc = fire.head.y;
    if (cell.slope_tan > 0.0) {
        // GroundEllipse::spread_rate: chord and axis onto the slope plane, the rate back off it
        let cos_slope = 1.0 / sqrt(1.0 + cell.slope_tan * cell.slope_tan);
        let k_up = 1.0 / cos_slope - 1.0;
        let dc = up.x * xs + up.y * ys;
        xs = xs + k_up * dc * up.x;
        ys = ys + k_up * dc * up.y;
        let dh = up.x * hs + up.y * hc;
        let ax = hs + k_up * dh * up.x;
        let ay = hc + k_up * dh * up.y;
        let n = sqrt(ax * ax + ay * ay);
        if (n > 0.0) {
            hs = ax / n;
            hc = ay / n;
        }
        let rate_s = rate_with_crown(ros, fire.lb, crown, hs, hc, xs, ys);
        let dr = up.x * rate_s.x + up.y * rate_s.y;
        let rate = vec2<f32>(rate_s.x + (cos_slope - 1.0) * dr * up.x, rate_s.y + (cos_slope - 1.0) * dr * up.y);
        out_pos[v] = q + params.dt_min * rate;
        return;
    }
    out_pos[v] = q + params.dt_min * rate_with_crown(ros, fire.lb, crown, hs, hc, xs, ys);
}
