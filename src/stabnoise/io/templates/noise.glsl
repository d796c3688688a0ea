// stabnoise ${version}: quadratic B-spline noise of a ${shape} table.
// Values lie in [${lo}, ${hi}] (the noise's output range); seed: ${seed}.
// Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.
// Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2
// on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).
//
// ${version_note}
// Bind the table${texture_file}, little-endian float32 in C order, as an R32F ${texture} of
// ${texture_size} (the last table axis runs along the width); it is read with texelFetch only,
// so no filtering or mipmaps are needed.

#ifdef GL_ES
precision highp float;
precision highp int;
precision highp ${sampler};
#endif

${table_declaration}

#define ${NAME}_LO ${lo}
#define ${NAME}_HI ${hi}
#define ${NAME}_FBM_OCTAVES ${octaves}
#define ${NAME}_FBM_LACUNARITY ${lacunarity}
#define ${NAME}_FBM_GAIN ${gain}
#define ${NAME}_MAX_OCTAVES ${max_octaves}

// Cells m-1, m, m+1 (wrapped into [0, n)), their quadratic B-spline weights along one axis and the
// weights' derivatives d/dp (-t, 2t - 1, 1 - t).
void ${name}_axis(float p, int n, out ivec3 cells, out vec3 weights, out vec3 slopes)
{
    float m = ceil(p - 0.5);
    float t = m - (p - 0.5);
    weights = vec3(0.5 * t * t, 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t), 0.5 * (1.0 - t) * (1.0 - t));
    slopes = vec3(-t, 2.0 * t - 1.0, 1.0 - t);
    float size = float(n);
    // floor-based modulo: GLSL leaves % of negative integers undefined
    int c = int(m - size * floor(m / size));
    if (c >= n) c -= n;  // a rounding of the division can land one period off
    if (c < 0) c += n;
    cells = ivec3(c == 0 ? n - 1 : c - 1, c, c == n - 1 ? 0 : c + 1);
}

// The noise at p and its analytic gradient (d/dp_k along table axis k, as TableNoise.gradient) in one
// pass over the 3^d texels: (value, gradient). Component k of p indexes table axis k.
${value_gradient} ${name}_value_gradient(${point} p)
{
#if DIM == 1
    ivec2 size = textureSize(${name}_table, 0);
    ivec3 c0;
    vec3 w0, d0;
    ${name}_axis(p, size.x, c0, w0, d0);
    vec2 result = vec2(0.0);
    for (int i = 0; i < 3; ++i)
        result += vec2(w0[i], d0[i]) * texelFetch(${name}_table, ivec2(c0[i], 0), 0).r;
#elif DIM == 2
    ivec2 size = textureSize(${name}_table, 0);
    ivec3 c0, c1;
    vec3 w0, w1, d0, d1;
    ${name}_axis(p.x, size.y, c0, w0, d0);
    ${name}_axis(p.y, size.x, c1, w1, d1);
    vec3 result = vec3(0.0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            result += vec3(w0[i] * w1[j], d0[i] * w1[j], w0[i] * d1[j])
                * texelFetch(${name}_table, ivec2(c1[j], c0[i]), 0).r;
#elif DIM == 3
    ivec3 size = textureSize(${name}_table, 0);
    ivec3 c0, c1, c2;
    vec3 w0, w1, w2, d0, d1, d2;
    ${name}_axis(p.x, size.z, c0, w0, d0);
    ${name}_axis(p.y, size.y, c1, w1, d1);
    ${name}_axis(p.z, size.x, c2, w2, d2);
    vec4 result = vec4(0.0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                result += vec4(w0[i] * w1[j] * w2[k], d0[i] * w1[j] * w2[k], w0[i] * d1[j] * w2[k],
                               w0[i] * w1[j] * d2[k])
                    * texelFetch(${name}_table, ivec3(c2[k], c1[j], c0[i]), 0).r;
#endif
    return result;
}

// The noise at p; the value lies in [${NAME}_LO, ${NAME}_HI] (a compiler drops the unused gradient).
float ${name}(${point} p)
{
    return ${name}_value_gradient(p).x;
}

// The analytic gradient of the noise at p.
${point} ${name}_gradient(${point} p)
{
    return ${name}_value_gradient(p).${gradient_part};
}

// Per-band offsets o_b (lattice units), so that the lattices of the bands do not line up.
const ${point} ${name}_band_offsets[${max_octaves}] = ${point}[${max_octaves}](
${band_offsets}
);

// Fractal sum of `octaves` bands (at most MAX_OCTAVES): sum of gain^b * noise(lacunarity^b * p + o_b),
// as stabnoise.fbm with its default options; for gain > 0 the range is [LO, HI] times sum gain^b.
float ${name}_fbm(${point} p, int octaves, float lacunarity, float gain)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    for (int b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); ++b) {
        value += amplitude * ${name}(frequency * p + ${name}_band_offsets[b]);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

float ${name}_fbm(${point} p)
{
    return ${name}_fbm(p, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN);
}

// ===== Combinators over the noise: ridged and hybrid multifractal, billow, ping-pong, domain warp =====
// As stabnoise.MultifractalNoise and stabnoise.DomainWarpNoise with their default band options (band b at
// frequency lacunarity^b, weight gain^b, offset o_b); each function's range is the library's .range.
// Each has an overload with only p that uses the defaults below and the fBm's.
#define ${NAME}_RIDGED_OFFSET ${ridged_offset}
#define ${NAME}_RIDGE_GAIN ${ridge_gain}
#define ${NAME}_HYBRID_OFFSET ${hybrid_offset}
#define ${NAME}_PINGPONG_STRENGTH ${pingpong_strength}
#define ${NAME}_WARP_AMPLITUDE ${warp_amplitude}

// Shifts c_k of the warp's components: component k is the fBm at p + c_k.
const ${point} ${name}_warp_shifts[${dim}] = ${point}[${dim}](
${warp_shifts}
);

// Ridged multifractal (Musgrave): s_0 = (offset - |n_0|)^2, s_b = clamp(ridge_gain * s_{b-1}, 0, 1) *
// (offset - |n_b|)^2, value = sum of gain^b * s_b.
float ${name}_ridged(${point} p, int octaves, float lacunarity, float gain, float offset, float ridge_gain)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    float s = 0.0;
    for (int b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); ++b) {
        float ridge = offset - abs(${name}(frequency * p + ${name}_band_offsets[b]));
        float weight = b == 0 ? 1.0 : clamp(ridge_gain * s, 0.0, 1.0);
        s = weight * ridge * ridge;
        value += amplitude * s;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Billow: sum of gain^b * (2 |n_b| - 1).
float ${name}_billow(${point} p, int octaves, float lacunarity, float gain)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    for (int b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); ++b) {
        value += amplitude * (2.0 * abs(${name}(frequency * p + ${name}_band_offsets[b])) - 1.0);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Hybrid multifractal (Musgrave): P_0 = n_0 + offset, P_b = min(P_{b-1}, 1) * gain^b * (n_b + offset),
// value = sum of P_b.
float ${name}_hybrid(${point} p, int octaves, float lacunarity, float gain, float offset)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    float term = 0.0;
    for (int b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); ++b) {
        float signal = amplitude * (${name}(frequency * p + ${name}_band_offsets[b]) + offset);
        term = b == 0 ? signal : min(term, 1.0) * signal;
        value += term;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Ping-pong (FastNoiseLite's): sum of gain^b * (2 T(strength * (n_b + 1)) - 1), T(t) = 1 - |t mod 2 - 1|.
float ${name}_pingpong(${point} p, int octaves, float lacunarity, float gain, float strength)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    for (int b = 0; b < min(octaves, ${NAME}_MAX_OCTAVES); ++b) {
        float t = strength * (${name}(frequency * p + ${name}_band_offsets[b]) + 1.0);
        value += amplitude * (1.0 - 2.0 * abs(mod(t, 2.0) - 1.0));
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Domain warp: the noise at p + amplitude * w(p), w_k(p) = fbm(p + c_k, octaves, lacunarity, gain).
float ${name}_warp(${point} p, float amplitude, int octaves, float lacunarity, float gain)
{
#if DIM == 1
    float w = ${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain);
#elif DIM == 2
    vec2 w = vec2(${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                  ${name}_fbm(p + ${name}_warp_shifts[1], octaves, lacunarity, gain));
#elif DIM == 3
    vec3 w = vec3(${name}_fbm(p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                  ${name}_fbm(p + ${name}_warp_shifts[1], octaves, lacunarity, gain),
                  ${name}_fbm(p + ${name}_warp_shifts[2], octaves, lacunarity, gain));
#endif
    return ${name}(p + amplitude * w);
}

float ${name}_ridged(${point} p)
{
    return ${name}_ridged(p, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN, ${NAME}_RIDGED_OFFSET,
                          ${NAME}_RIDGE_GAIN);
}

float ${name}_billow(${point} p)
{
    return ${name}_billow(p, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN);
}

float ${name}_hybrid(${point} p)
{
    return ${name}_hybrid(p, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN, ${NAME}_HYBRID_OFFSET);
}

float ${name}_pingpong(${point} p)
{
    return ${name}_pingpong(p, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN,
                            ${NAME}_PINGPONG_STRENGTH);
}

float ${name}_warp(${point} p)
{
    return ${name}_warp(p, ${NAME}_WARP_AMPLITUDE, ${NAME}_FBM_OCTAVES, ${NAME}_FBM_LACUNARITY, ${NAME}_FBM_GAIN);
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
#define ${NAME}_CELLULAR_F1 0
#define ${NAME}_CELLULAR_F2 1
#define ${NAME}_CELLULAR_F2_MINUS_F1 2
#define ${NAME}_CELLULAR_VALUE 3
#define ${NAME}_CELLULAR_EUCLIDEAN 0
#define ${NAME}_CELLULAR_MANHATTAN 1
#define ${NAME}_CELLULAR_CHEBYSHEV 2

// The table's sizes in table axis order (unused axes 1).
ivec3 ${name}_cellular_sizes()
{
#if DIM == 1
    return ivec3(textureSize(${name}_table, 0).x, 1, 1);
#elif DIM == 2
    ivec2 size = textureSize(${name}_table, 0);
    return ivec3(size.y, size.x, 1);
#elif DIM == 3
    ivec3 size = textureSize(${name}_table, 0);
    return ivec3(size.z, size.y, size.x);
#endif
}

int ${name}_cellular_wrap(int i, int n)
{
    while (i < 0) i += n;
    while (i >= n) i -= n;
    return i;
}

// Position (k < DIM) of the feature point in cell c (wrapped, table axis order) within the cell; k = DIM:
// the cell value.
float ${name}_cellular_position(ivec3 c, int k, float jitter)
{
    ivec3 n = ${name}_cellular_sizes();
    ivec3 at = ivec3(${name}_cellular_wrap(c.x + k * n.x / (${dim} + 1), n.x),
                     ${name}_cellular_wrap(c.y + k * n.y / (${dim} + 1), n.y),
                     ${name}_cellular_wrap(c.z + k * n.z / (${dim} + 1), n.z));
#if DIM == 1
    float t = texelFetch(${name}_table, ivec2(at.x, 0), 0).r;
#elif DIM == 2
    float t = texelFetch(${name}_table, ivec2(at.y, at.x), 0).r;
#elif DIM == 3
    float t = texelFetch(${name}_table, ivec3(at.z, at.y, at.x), 0).r;
#endif
    if (k == ${dim}) return t;
    // halves first: HI - LO of float32 bounds may overflow (halving is exact, the ratio the same)
    float u = (0.5 * t - 0.5 * ${NAME}_LO) / (0.5 * ${NAME}_HI - 0.5 * ${NAME}_LO);
    float sign = (c[k] - 2 * (c[k] / 2)) == 1 ? -1.0 : 1.0;
    float q = 0.5 + jitter * sign * (u - 0.5);
    float low = ceil((1.0 - jitter) / 2.0 * 256.0);
    float high = min(floor((1.0 + jitter) / 2.0 * 256.0), 255.0);
    return clamp(roundEven(q * 256.0), low, high) / 256.0;
}

float ${name}_cellular_fold(float measure, float delta, int distance)
{
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) return measure + delta * delta;
    if (distance == ${NAME}_CELLULAR_MANHATTAN) return measure + abs(delta);
    return max(measure, abs(delta));
}

// (F1, F2, cell value) at p: the cells of shells max|o| = r around p's cell, r = 1, 2, ..., until no cell
// of the next shell can be nearer than F2.
vec3 ${name}_cellular_search(${point} p, int distance, float jitter)
{
    ivec3 n = ${name}_cellular_sizes();
    vec3 point3 = vec3(0.0);
#if DIM == 1
    point3.x = p;
#elif DIM == 2
    point3.xy = p;
#elif DIM == 3
    point3 = p;
#endif
    vec3 fl = floor(point3);
    vec3 f = point3 - fl;
    ivec3 cell = ivec3(fl - vec3(n) * floor(fl / vec3(n)));  // floor-based modulo, then wrapped exactly
    cell = ivec3(${name}_cellular_wrap(cell.x, n.x), ${name}_cellular_wrap(cell.y, n.y),
                 ${name}_cellular_wrap(cell.z, n.z));
    float qmin = ceil((1.0 - jitter) / 2.0 * 256.0) / 256.0;
    float qmax = floor((1.0 + jitter) / 2.0 * 256.0) / 256.0;
    float b1 = 3.0e38, b2 = 3.0e38;
    ivec3 nearest = cell;
    for (int r = 1; r < 16; ++r) {
        if (r > 1) {
            float gap = 3.0e38;
            for (int a = 0; a < ${dim}; ++a)
                gap = min(gap, min((float(r) + qmin) - f[a], f[a] - (qmax - float(r))));
            if (!(${name}_cellular_fold(0.0, gap, distance) < b2)) break;
        }
        ivec3 o = ivec3(0);
        for (int a = 0; a < ${dim}; ++a) o[a] = -r;
        for (int step = 0; step < 100000; ++step) {
            bool edge = r == 1;
            for (int a = 0; a < ${dim}; ++a) edge = edge || o[a] == r || o[a] == -r;
            if (edge) {
                ivec3 c = ivec3(${name}_cellular_wrap(cell.x + o.x, n.x), ${name}_cellular_wrap(cell.y + o.y, n.y),
                                ${name}_cellular_wrap(cell.z + o.z, n.z));
                float m = 0.0;
                for (int a = 0; a < ${dim}; ++a)
                    m = ${name}_cellular_fold(m, ${name}_cellular_position(c, a, jitter) + (float(o[a]) - f[a]),
                                              distance);
                if (m < b1) {
                    b2 = b1;
                    b1 = m;
                    nearest = c;
                } else if (m < b2) {
                    b2 = m;
                }
            }
            int a = ${dim} - 1;  // next offset, last axis fastest
            while (a >= 0 && o[a] == r) {
                o[a] = -r;
                --a;
            }
            if (a < 0) break;
            o[a] += 1;
        }
    }
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) {
        b1 = sqrt(b1);
        b2 = sqrt(b2);
    }
    return vec3(b1, b2, ${name}_cellular_position(nearest, ${dim}, jitter));
}

// Cellular noise at p: cell_return NAME_CELLULAR_F1/F2/F2_MINUS_F1/VALUE, distance
// NAME_CELLULAR_EUCLIDEAN/MANHATTAN/CHEBYSHEV, jitter in [0, 1] (stabnoise's default: 1).
float ${name}_cellular(${point} p, int cell_return, int distance, float jitter)
{
    vec3 result = ${name}_cellular_search(p, distance, jitter);
    if (cell_return == ${NAME}_CELLULAR_F2_MINUS_F1) return result.y - result.x;
    if (cell_return == ${NAME}_CELLULAR_F1) return result.x;
    if (cell_return == ${NAME}_CELLULAR_F2) return result.y;
    return result.z;
}
// ---- end of cellular noise ------------------------------------------------------------------------
