// stabnoise ${version}: quadratic B-spline noise of a ${shape} table.
// Values lie in [${lo}, ${hi}] (the noise's output range); seed: ${seed}.
// Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.
// Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2
// on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).
//
// WGSL module (WebGPU, wgpu, Bevy), no entry point: add it to your shader source and call
//     ${name}(p), ${name}_gradient(p), ${name}_fbm(p, octaves, lacunarity, gain)
// (defaults ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN). Bind the table${texture_file},
// little-endian float32 in C order, as an r32float ${texture} of ${texture_size}
// (the last table axis runs along the width) at @group(${group}) @binding(${binding}), sample type
// unfilterable-float; it is read with textureLoad only, so no sampler, filtering or mipmaps are needed.

@group(${group}) @binding(${binding}) var ${name}_table: ${texture};

const ${NAME}_LO: f32 = ${lo};
const ${NAME}_HI: f32 = ${hi};
const ${NAME}_FBM_OCTAVES: i32 = ${octaves};
const ${NAME}_FBM_LACUNARITY: f32 = ${lacunarity};
const ${NAME}_FBM_GAIN: f32 = ${gain};
const ${NAME}_MAX_OCTAVES: i32 = ${max_octaves};

// Cells m-1, m, m+1 (wrapped into [0, n)), their quadratic B-spline weights along one axis and the
// weights' derivatives d/dp (-t, 2t - 1, 1 - t).
struct ${name}_taps {
    cells: vec3<i32>,
    weights: vec3<f32>,
    slopes: vec3<f32>,
}

fn ${name}_axis(p: f32, n: i32) -> ${name}_taps {
    let m = ceil(p - 0.5);
    let t = m - (p - 0.5);
    let weights = vec3<f32>(0.5 * t * t, 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t), 0.5 * (1.0 - t) * (1.0 - t));
    let slopes = vec3<f32>(-t, 2.0 * t - 1.0, 1.0 - t);
    let size = f32(n);
    // floor-based modulo: % keeps the sign of negative coordinates
    var c = i32(m - size * floor(m / size));
    if (c >= n) { c -= n; }  // a rounding of the division can land one period off
    if (c < 0) { c += n; }
    let cells = vec3<i32>(select(c - 1, n - 1, c == 0), c, select(c + 1, 0, c == n - 1));
    return ${name}_taps(cells, weights, slopes);
}

// The noise at p and its analytic gradient (d/dp_k along table axis k, as TableNoise.gradient) in one
// pass over the 3^d texels: (value, gradient). Component k of p indexes table axis k.
fn ${name}_value_gradient(p: ${point}) -> ${value_gradient} {
#if DIM == 1
    let size = vec2<i32>(textureDimensions(${name}_table));
    let a0 = ${name}_axis(p, size.x);
    var result = vec2<f32>(0.0);
    for (var i = 0; i < 3; i++) {
        result += vec2<f32>(a0.weights[i], a0.slopes[i]) * textureLoad(${name}_table, vec2<i32>(a0.cells[i], 0), 0).r;
    }
#elif DIM == 2
    let size = vec2<i32>(textureDimensions(${name}_table));
    let a0 = ${name}_axis(p.x, size.y);
    let a1 = ${name}_axis(p.y, size.x);
    var result = vec3<f32>(0.0);
    for (var i = 0; i < 3; i++) {
        for (var j = 0; j < 3; j++) {
            result += vec3<f32>(a0.weights[i] * a1.weights[j], a0.slopes[i] * a1.weights[j],
                                a0.weights[i] * a1.slopes[j])
                * textureLoad(${name}_table, vec2<i32>(a1.cells[j], a0.cells[i]), 0).r;
        }
    }
#elif DIM == 3
    let size = vec3<i32>(textureDimensions(${name}_table));
    let a0 = ${name}_axis(p.x, size.z);
    let a1 = ${name}_axis(p.y, size.y);
    let a2 = ${name}_axis(p.z, size.x);
    var result = vec4<f32>(0.0);
    for (var i = 0; i < 3; i++) {
        for (var j = 0; j < 3; j++) {
            for (var k = 0; k < 3; k++) {
                result += vec4<f32>(a0.weights[i] * a1.weights[j] * a2.weights[k],
                                    a0.slopes[i] * a1.weights[j] * a2.weights[k],
                                    a0.weights[i] * a1.slopes[j] * a2.weights[k],
                                    a0.weights[i] * a1.weights[j] * a2.slopes[k])
                    * textureLoad(${name}_table, vec3<i32>(a2.cells[k], a1.cells[j], a0.cells[i]), 0).r;
            }
        }
    }
#endif
    return result;
}

// The noise at p; the value lies in [${NAME}_LO, ${NAME}_HI] (a compiler drops the unused gradient).
fn ${name}(p: ${point}) -> f32 {
    return ${name}_value_gradient(p).x;
}

// The analytic gradient of the noise at p.
fn ${name}_gradient(p: ${point}) -> ${point} {
    return ${name}_value_gradient(p).${gradient_part};
}

// Per-band offsets o_b (lattice units), so that the lattices of the bands do not line up.
const ${name}_band_offsets = array<${point}, ${max_octaves}>(
${band_offsets}
);

// Fractal sum of `octaves` bands (at most MAX_OCTAVES): sum of gain^b * noise(lacunarity^b * p + o_b),
// as stabnoise.fbm with its default options; for gain > 0 the range is [LO, HI] times sum gain^b.
fn ${name}_fbm(p: ${point}, octaves: i32, lacunarity: f32, gain: f32) -> f32 {
    var value = 0.0;
    var amplitude = 1.0;
    var frequency = 1.0;
    for (var b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); b++) {
        value += amplitude * ${name}(frequency * p + ${name}_band_offsets[b]);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// ===== Combinators over the noise: ridged and hybrid multifractal, billow, ping-pong, domain warp =====
// As stabnoise.MultifractalNoise and stabnoise.DomainWarpNoise with their default band options (band b at
// frequency lacunarity^b, weight gain^b, offset o_b); each function's range is the library's .range.
// Their defaults beyond the fBm's:
const ${NAME}_RIDGED_OFFSET: f32 = ${ridged_offset};
const ${NAME}_RIDGE_GAIN: f32 = ${ridge_gain};
const ${NAME}_HYBRID_OFFSET: f32 = ${hybrid_offset};
const ${NAME}_PINGPONG_STRENGTH: f32 = ${pingpong_strength};
const ${NAME}_WARP_AMPLITUDE: f32 = ${warp_amplitude};

// Shifts c_k of the warp's components: component k is the fBm at p + c_k.
const ${name}_warp_shifts = array<${point}, ${dim}>(
${warp_shifts}
);

// Ridged multifractal (Musgrave): s_0 = (offset - |n_0|)^2, s_b = clamp(ridge_gain * s_{b-1}, 0, 1) *
// (offset - |n_b|)^2, value = sum of gain^b * s_b.
fn ${name}_ridged(p: ${point}, octaves: i32, lacunarity: f32, gain: f32, offset: f32, ridge_gain: f32) -> f32 {
    var value = 0.0;
    var amplitude = 1.0;
    var frequency = 1.0;
    var s = 0.0;
    for (var b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); b++) {
        let ridge = offset - abs(${name}(frequency * p + ${name}_band_offsets[b]));
        let weight = select(clamp(ridge_gain * s, 0.0, 1.0), 1.0, b == 0);
        s = weight * ridge * ridge;
        value += amplitude * s;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Billow: sum of gain^b * (2 |n_b| - 1).
fn ${name}_billow(p: ${point}, octaves: i32, lacunarity: f32, gain: f32) -> f32 {
    var value = 0.0;
    var amplitude = 1.0;
    var frequency = 1.0;
    for (var b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); b++) {
        value += amplitude * (2.0 * abs(${name}(frequency * p + ${name}_band_offsets[b])) - 1.0);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Hybrid multifractal (Musgrave): P_0 = n_0 + offset, P_b = min(P_{b-1}, 1) * gain^b * (n_b + offset),
// value = sum of P_b.
fn ${name}_hybrid(p: ${point}, octaves: i32, lacunarity: f32, gain: f32, offset: f32) -> f32 {
    var value = 0.0;
    var amplitude = 1.0;
    var frequency = 1.0;
    var term = 0.0;
    for (var b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); b++) {
        let signal = amplitude * (${name}(frequency * p + ${name}_band_offsets[b]) + offset);
        term = select(min(term, 1.0) * signal, signal, b == 0);
        value += term;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Ping-pong (FastNoiseLite's): sum of gain^b * (2 T(strength * (n_b + 1)) - 1), T(t) = 1 - |t mod 2 - 1|
// (a floor-based mod: WGSL's % keeps the sign of t).
fn ${name}_pingpong(p: ${point}, octaves: i32, lacunarity: f32, gain: f32, strength: f32) -> f32 {
    var value = 0.0;
    var amplitude = 1.0;
    var frequency = 1.0;
    for (var b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); b++) {
        let t = strength * (${name}(frequency * p + ${name}_band_offsets[b]) + 1.0);
        value += amplitude * (1.0 - 2.0 * abs(t - 2.0 * floor(0.5 * t) - 1.0));
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Domain warp: the noise at p + amplitude * w(p), w_k(p) = fbm(p + c_k, octaves, lacunarity, gain).
fn ${name}_warp(p: ${point}, amplitude: f32, octaves: i32, lacunarity: f32, gain: f32) -> f32 {
#if DIM == 1
    let w = ${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain);
#elif DIM == 2
    let w = vec2<f32>(${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                      ${name}_fbm(p + ${name}_warp_shifts[1], octaves, lacunarity, gain));
#elif DIM == 3
    let w = vec3<f32>(${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                      ${name}_fbm(p + ${name}_warp_shifts[1], octaves, lacunarity, gain),
                      ${name}_fbm(p + ${name}_warp_shifts[2], octaves, lacunarity, gain));
#endif
    return ${name}(p + amplitude * w);
}
// ===== end of the combinators =====

// ---- cellular noise -------------------------------------------------------------------------------
// Cellular (Worley) noise on this table, as stabnoise.CellularNoise(table) with its default shifts: one
// feature point per lattice cell c (wrapped into the table), component k at c_k + q_k,
// q_k = 1/2 + jitter * (-1)^c_k * ((T[c + s_k] - LO) / (HI - LO) - 1/2) rounded to 2^-8 within
// [(1 - jitter)/2, (1 + jitter)/2], s_k = k * size_a / (DIM + 1) along every axis a; the cell value is
// T[c + s_DIM]. ${name}_cellular returns F1, F2, F2 - F1 (distances to the nearest and second-nearest
// feature points, square-rooted for euclidean) or the nearest point's cell value; the search is exact.
// Computed in float32, so positions exactly halfway between two 2^-8 steps may round to the other one.
const ${NAME}_CELLULAR_F1: i32 = 0;
const ${NAME}_CELLULAR_F2: i32 = 1;
const ${NAME}_CELLULAR_F2_MINUS_F1: i32 = 2;
const ${NAME}_CELLULAR_VALUE: i32 = 3;
const ${NAME}_CELLULAR_EUCLIDEAN: i32 = 0;
const ${NAME}_CELLULAR_MANHATTAN: i32 = 1;
const ${NAME}_CELLULAR_CHEBYSHEV: i32 = 2;

// The table's sizes in table axis order (unused axes 1).
fn ${name}_cellular_sizes() -> vec3<i32> {
#if DIM == 1
    return vec3<i32>(i32(textureDimensions(${name}_table).x), 1, 1);
#elif DIM == 2
    let size = vec2<i32>(textureDimensions(${name}_table));
    return vec3<i32>(size.y, size.x, 1);
#elif DIM == 3
    let size = vec3<i32>(textureDimensions(${name}_table));
    return vec3<i32>(size.z, size.y, size.x);
#endif
}

fn ${name}_cellular_wrap(i: i32, n: i32) -> i32 {
    var j = i;
    while (j < 0) { j += n; }
    while (j >= n) { j -= n; }
    return j;
}

// Position (k < DIM) of the feature point in cell c (wrapped, table axis order) within the cell; k = DIM:
// the cell value.
fn ${name}_cellular_position(c: vec3<i32>, k: i32, jitter: f32) -> f32 {
    let n = ${name}_cellular_sizes();
    let at = vec3<i32>(${name}_cellular_wrap(c.x + k * n.x / (${dim} + 1), n.x),
                       ${name}_cellular_wrap(c.y + k * n.y / (${dim} + 1), n.y),
                       ${name}_cellular_wrap(c.z + k * n.z / (${dim} + 1), n.z));
#if DIM == 1
    let t = textureLoad(${name}_table, vec2<i32>(at.x, 0), 0).r;
#elif DIM == 2
    let t = textureLoad(${name}_table, vec2<i32>(at.y, at.x), 0).r;
#elif DIM == 3
    let t = textureLoad(${name}_table, vec3<i32>(at.z, at.y, at.x), 0).r;
#endif
    if (k == ${dim}) { return t; }
    // halves first: HI - LO of float32 bounds may overflow (halving is exact, the ratio the same)
    let u = (0.5 * t - 0.5 * ${NAME}_LO) / (0.5 * ${NAME}_HI - 0.5 * ${NAME}_LO);
    let sign = select(1.0, -1.0, c[k] % 2 == 1);
    let q = 0.5 + jitter * sign * (u - 0.5);
    let low = ceil((1.0 - jitter) / 2.0 * 256.0);
    let high = min(floor((1.0 + jitter) / 2.0 * 256.0), 255.0);
    return clamp(round(q * 256.0), low, high) / 256.0;  // round: ties to even, as numpy's rint
}

fn ${name}_cellular_fold(measure: f32, delta: f32, distance: i32) -> f32 {
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) { return measure + delta * delta; }
    if (distance == ${NAME}_CELLULAR_MANHATTAN) { return measure + abs(delta); }
    return max(measure, abs(delta));
}

// (F1, F2, cell value) at p: the cells of shells max|o| = r around p's cell, r = 1, 2, ..., until no cell
// of the next shell can be nearer than F2.
fn ${name}_cellular_search(p: ${point}, distance: i32, jitter: f32) -> vec3<f32> {
    let n = ${name}_cellular_sizes();
    var point3 = vec3<f32>(0.0);
#if DIM == 1
    point3.x = p;
#elif DIM == 2
    point3 = vec3<f32>(p, 0.0);
#elif DIM == 3
    point3 = p;
#endif
    let fl = floor(point3);
    let f = point3 - fl;
    var cell = vec3<i32>(fl - vec3<f32>(n) * floor(fl / vec3<f32>(n)));  // floor-based modulo, then exact
    cell = vec3<i32>(${name}_cellular_wrap(cell.x, n.x), ${name}_cellular_wrap(cell.y, n.y),
                     ${name}_cellular_wrap(cell.z, n.z));
    let qmin = ceil((1.0 - jitter) / 2.0 * 256.0) / 256.0;
    let qmax = floor((1.0 + jitter) / 2.0 * 256.0) / 256.0;
    var b1 = 3.0e38;
    var b2 = 3.0e38;
    var nearest = cell;
    for (var r = 1; r < 16; r++) {
        if (r > 1) {
            var gap = 3.0e38;
            for (var a = 0; a < ${dim}; a++) {
                gap = min(gap, min((f32(r) + qmin) - f[a], f[a] - (qmax - f32(r))));
            }
            if (!(${name}_cellular_fold(0.0, gap, distance) < b2)) { break; }
        }
        var o = vec3<i32>(0);
        for (var a = 0; a < ${dim}; a++) { o[a] = -r; }
        loop {
            var edge = r == 1;
            for (var a = 0; a < ${dim}; a++) { edge = edge || o[a] == r || o[a] == -r; }
            if (edge) {
                let c = vec3<i32>(${name}_cellular_wrap(cell.x + o.x, n.x), ${name}_cellular_wrap(cell.y + o.y, n.y),
                                  ${name}_cellular_wrap(cell.z + o.z, n.z));
                var m = 0.0;
                for (var a = 0; a < ${dim}; a++) {
                    m = ${name}_cellular_fold(m, ${name}_cellular_position(c, a, jitter) + (f32(o[a]) - f[a]), distance);
                }
                if (m < b1) {
                    b2 = b1;
                    b1 = m;
                    nearest = c;
                } else if (m < b2) {
                    b2 = m;
                }
            }
            var a = ${dim} - 1;  // next offset, last axis fastest
            while (a >= 0 && o[a] == r) {
                o[a] = -r;
                a -= 1;
            }
            if (a < 0) { break; }
            o[a] += 1;
        }
    }
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) {
        b1 = sqrt(b1);
        b2 = sqrt(b2);
    }
    return vec3<f32>(b1, b2, ${name}_cellular_position(nearest, ${dim}, jitter));
}

// Cellular noise at p: cell_return NAME_CELLULAR_F1/F2/F2_MINUS_F1/VALUE, distance
// NAME_CELLULAR_EUCLIDEAN/MANHATTAN/CHEBYSHEV, jitter in [0, 1] (stabnoise's default: 1).
fn ${name}_cellular(p: ${point}, cell_return: i32, distance: i32, jitter: f32) -> f32 {
    let result = ${name}_cellular_search(p, distance, jitter);
    if (cell_return == ${NAME}_CELLULAR_F2_MINUS_F1) { return result.y - result.x; }
    if (cell_return == ${NAME}_CELLULAR_F1) { return result.x; }
    if (cell_return == ${NAME}_CELLULAR_F2) { return result.y; }
    return result.z;
}
// ---- end of cellular noise ------------------------------------------------------------------------
