// stabnoise ${version}: quadratic B-spline noise of a ${shape} table.
// Values lie in [${lo}, ${hi}] (the noise's output range); seed: ${seed}.
// Point component k indexes table axis k; table value i sits at lattice coordinate i; periodic.
// Per axis: m = ceil(p - 1/2), t = m - (p - 1/2); weights t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2
// on cells m-1, m, m+1 (mod size); 2D/3D is the tensor product (Yoon & Lee 2007, Cook & DeRose 2005).
//
// HLSL include (Shader Model 5.0 and later; Unity, Unreal), no entry point. Load the table${texture_file},
// little-endian float32 in C order, as an R32_FLOAT ${texture} of ${texture_size}
// (the last table axis runs along the width) and pass it to the functions:
//     ${name}(table, p), ${name}_gradient(table, p), ${name}_fbm(table, p[, octaves, lacunarity, gain]).
// Or #define ${NAME}_TABLE as the name of your global ${texture} before the #include and
// call ${name}(p), ${name}_gradient(p), ${name}_fbm(p, ...) without it.
// The table is read with Load only, so no sampler, filtering or mipmaps are needed.

#ifndef ${NAME}_HLSL
#define ${NAME}_HLSL

#define ${NAME}_LO ${lo}
#define ${NAME}_HI ${hi}
#define ${NAME}_FBM_OCTAVES ${octaves}
#define ${NAME}_FBM_LACUNARITY ${lacunarity}
#define ${NAME}_FBM_GAIN ${gain}
#define ${NAME}_MAX_OCTAVES ${max_octaves}

// Cells m-1, m, m+1 (wrapped into [0, n)), their quadratic B-spline weights along one axis and the
// weights' derivatives d/dp (-t, 2t - 1, 1 - t).
void ${name}_axis(float p, int n, out int3 cells, out float3 weights, out float3 slopes)
{
    float m = ceil(p - 0.5);
    float t = m - (p - 0.5);
    weights = float3(0.5 * t * t, 1.0 - 0.5 * t * t - 0.5 * (1.0 - t) * (1.0 - t), 0.5 * (1.0 - t) * (1.0 - t));
    slopes = float3(-t, 2.0 * t - 1.0, 1.0 - t);
    float size = (float)n;
    // floor-based modulo: % and fmod keep the sign of negative coordinates
    int c = (int)(m - size * floor(m / size));
    if (c >= n) c -= n;  // a rounding of the division can land one period off
    if (c < 0) c += n;
    cells = int3(c == 0 ? n - 1 : c - 1, c, c == n - 1 ? 0 : c + 1);
}

// The noise at p and its analytic gradient (d/dp_k along table axis k, as TableNoise.gradient) in one
// pass over the 3^d texels: (value, gradient). Component k of p indexes table axis k.
${value_gradient} ${name}_value_gradient(${texture} table, ${point} p)
{
#if DIM == 1
    uint width, height;
    table.GetDimensions(width, height);
    int3 c0;
    float3 w0, d0;
    ${name}_axis(p, (int)width, c0, w0, d0);
    float2 result = float2(0.0, 0.0);
    [unroll] for (int i = 0; i < 3; ++i)
        result += float2(w0[i], d0[i]) * table.Load(int3(c0[i], 0, 0));
#elif DIM == 2
    uint width, height;
    table.GetDimensions(width, height);
    int3 c0, c1;
    float3 w0, w1, d0, d1;
    ${name}_axis(p.x, (int)height, c0, w0, d0);
    ${name}_axis(p.y, (int)width, c1, w1, d1);
    float3 result = float3(0.0, 0.0, 0.0);
    [unroll] for (int i = 0; i < 3; ++i)
        [unroll] for (int j = 0; j < 3; ++j)
            result += float3(w0[i] * w1[j], d0[i] * w1[j], w0[i] * d1[j]) * table.Load(int3(c1[j], c0[i], 0));
#elif DIM == 3
    uint width, height, depth;
    table.GetDimensions(width, height, depth);
    int3 c0, c1, c2;
    float3 w0, w1, w2, d0, d1, d2;
    ${name}_axis(p.x, (int)depth, c0, w0, d0);
    ${name}_axis(p.y, (int)height, c1, w1, d1);
    ${name}_axis(p.z, (int)width, c2, w2, d2);
    float4 result = float4(0.0, 0.0, 0.0, 0.0);
    [unroll] for (int i = 0; i < 3; ++i)
        [unroll] for (int j = 0; j < 3; ++j)
            [unroll] for (int k = 0; k < 3; ++k)
                result += float4(w0[i] * w1[j] * w2[k], d0[i] * w1[j] * w2[k], w0[i] * d1[j] * w2[k],
                                 w0[i] * w1[j] * d2[k])
                    * table.Load(int4(c2[k], c1[j], c0[i], 0));
#endif
    return result;
}

// The noise at p; the value lies in [${NAME}_LO, ${NAME}_HI] (a compiler drops the unused gradient).
float ${name}(${texture} table, ${point} p)
{
    return ${name}_value_gradient(table, p).x;
}

// The analytic gradient of the noise at p.
${point} ${name}_gradient(${texture} table, ${point} p)
{
    return ${name}_value_gradient(table, p).${gradient_part};
}

// Per-band offsets o_b (lattice units), so that the lattices of the bands do not line up.
static const ${point} ${name}_band_offsets[${max_octaves}] = {
${band_offsets}
};

// Fractal sum of `octaves` bands (at most MAX_OCTAVES): sum of gain^b * noise(lacunarity^b * p + o_b),
// as stabnoise.fbm with its default options; for gain > 0 the range is [LO, HI] times sum gain^b.
float ${name}_fbm(${texture} table, ${point} p, int octaves = ${NAME}_FBM_OCTAVES,
                  float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    int bands = min(octaves, ${NAME}_MAX_OCTAVES);
    for (int b = 0; b < bands; ++b) {
        value += amplitude * ${name}(table, frequency * p + ${name}_band_offsets[b]);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

#ifdef ${NAME}_TABLE
${value_gradient} ${name}_value_gradient(${point} p) { return ${name}_value_gradient(${NAME}_TABLE, p); }
float ${name}(${point} p) { return ${name}(${NAME}_TABLE, p); }
${point} ${name}_gradient(${point} p) { return ${name}_gradient(${NAME}_TABLE, p); }
float ${name}_fbm(${point} p, int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                  float gain = ${NAME}_FBM_GAIN)
{
    return ${name}_fbm(${NAME}_TABLE, p, octaves, lacunarity, gain);
}
#endif

// ===== Combinators over the noise: ridged and hybrid multifractal, billow, ping-pong, domain warp =====
// As stabnoise.MultifractalNoise and stabnoise.DomainWarpNoise with their default band options (band b at
// frequency lacunarity^b, weight gain^b, offset o_b); each function's range is the library's .range.
#define ${NAME}_RIDGED_OFFSET ${ridged_offset}
#define ${NAME}_RIDGE_GAIN ${ridge_gain}
#define ${NAME}_HYBRID_OFFSET ${hybrid_offset}
#define ${NAME}_PINGPONG_STRENGTH ${pingpong_strength}
#define ${NAME}_WARP_AMPLITUDE ${warp_amplitude}

// Shifts c_k of the warp's components: component k is the fBm at p + c_k.
static const ${point} ${name}_warp_shifts[${dim}] = {
${warp_shifts}
};

// Ridged multifractal (Musgrave): s_0 = (offset - |n_0|)^2, s_b = clamp(ridge_gain * s_{b-1}, 0, 1) *
// (offset - |n_b|)^2, value = sum of gain^b * s_b.
float ${name}_ridged(${texture} table, ${point} p, int octaves = ${NAME}_FBM_OCTAVES,
                     float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN,
                     float offset = ${NAME}_RIDGED_OFFSET, float ridge_gain = ${NAME}_RIDGE_GAIN)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    float s = 0.0;
    int bands = min(octaves, ${NAME}_MAX_OCTAVES);
    for (int b = 0; b < bands; ++b) {
        float ridge = offset - abs(${name}(table, frequency * p + ${name}_band_offsets[b]));
        float weight = b == 0 ? 1.0 : saturate(ridge_gain * s);
        s = weight * ridge * ridge;
        value += amplitude * s;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Billow: sum of gain^b * (2 |n_b| - 1).
float ${name}_billow(${texture} table, ${point} p, int octaves = ${NAME}_FBM_OCTAVES,
                     float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    int bands = min(octaves, ${NAME}_MAX_OCTAVES);
    for (int b = 0; b < bands; ++b) {
        value += amplitude * (2.0 * abs(${name}(table, frequency * p + ${name}_band_offsets[b])) - 1.0);
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Hybrid multifractal (Musgrave): P_0 = n_0 + offset, P_b = min(P_{b-1}, 1) * gain^b * (n_b + offset),
// value = sum of P_b.
float ${name}_hybrid(${texture} table, ${point} p, int octaves = ${NAME}_FBM_OCTAVES,
                     float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN,
                     float offset = ${NAME}_HYBRID_OFFSET)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    float term = 0.0;
    int bands = min(octaves, ${NAME}_MAX_OCTAVES);
    for (int b = 0; b < bands; ++b) {
        float signal = amplitude * (${name}(table, frequency * p + ${name}_band_offsets[b]) + offset);
        term = b == 0 ? signal : min(term, 1.0) * signal;
        value += term;
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Ping-pong (FastNoiseLite's): sum of gain^b * (2 T(strength * (n_b + 1)) - 1), T(t) = 1 - |t mod 2 - 1|
// (a floor-based mod: HLSL's fmod keeps the sign of t).
float ${name}_pingpong(${texture} table, ${point} p, int octaves = ${NAME}_FBM_OCTAVES,
                       float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN,
                       float strength = ${NAME}_PINGPONG_STRENGTH)
{
    float value = 0.0;
    float amplitude = 1.0;
    float frequency = 1.0;
    int bands = min(octaves, ${NAME}_MAX_OCTAVES);
    for (int b = 0; b < bands; ++b) {
        float t = strength * (${name}(table, frequency * p + ${name}_band_offsets[b]) + 1.0);
        value += amplitude * (1.0 - 2.0 * abs(t - 2.0 * floor(0.5 * t) - 1.0));
        frequency *= lacunarity;
        amplitude *= gain;
    }
    return value;
}

// Domain warp: the noise at p + amplitude * w(p), w_k(p) = fbm(p + c_k, octaves, lacunarity, gain).
float ${name}_warp(${texture} table, ${point} p, float amplitude = ${NAME}_WARP_AMPLITUDE,
                   int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                   float gain = ${NAME}_FBM_GAIN)
{
#if DIM == 1
    float w = ${name}_fbm(table, p + ${name}_warp_shifts[0], octaves, lacunarity, gain);
#elif DIM == 2
    float2 w = float2(${name}_fbm(table, p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                      ${name}_fbm(table, p + ${name}_warp_shifts[1], octaves, lacunarity, gain));
#elif DIM == 3
    float3 w = float3(${name}_fbm(table, p + ${name}_warp_shifts[0], octaves, lacunarity, gain),
                      ${name}_fbm(table, p + ${name}_warp_shifts[1], octaves, lacunarity, gain),
                      ${name}_fbm(table, p + ${name}_warp_shifts[2], octaves, lacunarity, gain));
#endif
    return ${name}(table, p + amplitude * w);
}

#ifdef ${NAME}_TABLE
float ${name}_ridged(${point} p, int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                     float gain = ${NAME}_FBM_GAIN, float offset = ${NAME}_RIDGED_OFFSET,
                     float ridge_gain = ${NAME}_RIDGE_GAIN)
{
    return ${name}_ridged(${NAME}_TABLE, p, octaves, lacunarity, gain, offset, ridge_gain);
}
float ${name}_billow(${point} p, int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                     float gain = ${NAME}_FBM_GAIN)
{
    return ${name}_billow(${NAME}_TABLE, p, octaves, lacunarity, gain);
}
float ${name}_hybrid(${point} p, int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                     float gain = ${NAME}_FBM_GAIN, float offset = ${NAME}_HYBRID_OFFSET)
{
    return ${name}_hybrid(${NAME}_TABLE, p, octaves, lacunarity, gain, offset);
}
float ${name}_pingpong(${point} p, int octaves = ${NAME}_FBM_OCTAVES, float lacunarity = ${NAME}_FBM_LACUNARITY,
                       float gain = ${NAME}_FBM_GAIN, float strength = ${NAME}_PINGPONG_STRENGTH)
{
    return ${name}_pingpong(${NAME}_TABLE, p, octaves, lacunarity, gain, strength);
}
float ${name}_warp(${point} p, float amplitude = ${NAME}_WARP_AMPLITUDE, int octaves = ${NAME}_FBM_OCTAVES,
                   float lacunarity = ${NAME}_FBM_LACUNARITY, float gain = ${NAME}_FBM_GAIN)
{
    return ${name}_warp(${NAME}_TABLE, p, amplitude, octaves, lacunarity, gain);
}
#endif
// ===== end of the combinators =====

// ---- cellular noise -------------------------------------------------------------------------------
// Cellular (Worley) noise on this table, as stabnoise.CellularNoise(table) with its default shifts: one
// feature point per lattice cell c (wrapped into the table), component k at c_k + q_k,
// q_k = 1/2 + jitter * (-1)^c_k * ((T[c + s_k] - LO) / (HI - LO) - 1/2) rounded to 2^-8 within
// [(1 - jitter)/2, (1 + jitter)/2], s_k = k * size_a / (DIM + 1) along every axis a; the cell value is
// T[c + s_DIM]. ${name}_cellular(table, p, cell_return, distance, jitter) returns F1, F2, F2 - F1
// (distances to the nearest and second-nearest feature points, square-rooted for euclidean) or the
// nearest point's cell value; the search is exact. Computed in float32, so positions exactly halfway
// between two 2^-8 steps may round to the other one.
#define ${NAME}_CELLULAR_F1 0
#define ${NAME}_CELLULAR_F2 1
#define ${NAME}_CELLULAR_F2_MINUS_F1 2
#define ${NAME}_CELLULAR_VALUE 3
#define ${NAME}_CELLULAR_EUCLIDEAN 0
#define ${NAME}_CELLULAR_MANHATTAN 1
#define ${NAME}_CELLULAR_CHEBYSHEV 2

// The table's sizes in table axis order (unused axes 1).
int3 ${name}_cellular_sizes(${texture} table)
{
#if DIM == 1
    uint width, height;
    table.GetDimensions(width, height);
    return int3((int)width, 1, 1);
#elif DIM == 2
    uint width, height;
    table.GetDimensions(width, height);
    return int3((int)height, (int)width, 1);
#elif DIM == 3
    uint width, height, depth;
    table.GetDimensions(width, height, depth);
    return int3((int)depth, (int)height, (int)width);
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
float ${name}_cellular_position(${texture} table, int3 n, int3 c, int k, float jitter)
{
    int3 at = int3(${name}_cellular_wrap(c.x + k * n.x / (${dim} + 1), n.x),
                   ${name}_cellular_wrap(c.y + k * n.y / (${dim} + 1), n.y),
                   ${name}_cellular_wrap(c.z + k * n.z / (${dim} + 1), n.z));
#if DIM == 1
    float t = table.Load(int3(at.x, 0, 0));
#elif DIM == 2
    float t = table.Load(int3(at.y, at.x, 0));
#elif DIM == 3
    float t = table.Load(int4(at.z, at.y, at.x, 0));
#endif
    if (k == ${dim}) return t;
    // halves first: HI - LO of float32 bounds may overflow (halving is exact, the ratio the same)
    float u = (0.5 * t - 0.5 * ${NAME}_LO) / (0.5 * ${NAME}_HI - 0.5 * ${NAME}_LO);
    float sign = (c[k] - 2 * (c[k] / 2)) == 1 ? -1.0 : 1.0;
    float q = 0.5 + jitter * sign * (u - 0.5);
    float low = ceil((1.0 - jitter) / 2.0 * 256.0);
    float high = min(floor((1.0 + jitter) / 2.0 * 256.0), 255.0);
    return clamp(round(q * 256.0), low, high) / 256.0;
}

float ${name}_cellular_fold(float measure, float delta, int distance)
{
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) return measure + delta * delta;
    if (distance == ${NAME}_CELLULAR_MANHATTAN) return measure + abs(delta);
    return max(measure, abs(delta));
}

// (F1, F2, cell value) at p: the cells of shells max|o| = r around p's cell, r = 1, 2, ..., until no cell
// of the next shell can be nearer than F2.
float3 ${name}_cellular_search(${texture} table, ${point} p, int distance, float jitter)
{
    int3 n = ${name}_cellular_sizes(table);
    float3 point3 = float3(0.0, 0.0, 0.0);
#if DIM == 1
    point3.x = p;
#elif DIM == 2
    point3.xy = p;
#elif DIM == 3
    point3 = p;
#endif
    float3 fl = floor(point3);
    float3 f = point3 - fl;
    int3 cell = int3(fl - float3(n) * floor(fl / float3(n)));  // floor-based modulo, then wrapped exactly
    cell = int3(${name}_cellular_wrap(cell.x, n.x), ${name}_cellular_wrap(cell.y, n.y), ${name}_cellular_wrap(cell.z, n.z));
    float qmin = ceil((1.0 - jitter) / 2.0 * 256.0) / 256.0;
    float qmax = floor((1.0 + jitter) / 2.0 * 256.0) / 256.0;
    float b1 = 3.0e38, b2 = 3.0e38;
    int3 nearest = cell;
    for (int r = 1; r < 16; ++r) {
        if (r > 1) {
            float gap = 3.0e38;
            for (int a = 0; a < ${dim}; ++a)
                gap = min(gap, min(((float)r + qmin) - f[a], f[a] - (qmax - (float)r)));
            if (!(${name}_cellular_fold(0.0, gap, distance) < b2)) break;
        }
        int3 o = int3(0, 0, 0);
        for (int a = 0; a < ${dim}; ++a) o[a] = -r;
        for (int step = 0; step < 100000; ++step) {
            bool edge = r == 1;
            for (int a = 0; a < ${dim}; ++a) edge = edge || o[a] == r || o[a] == -r;
            if (edge) {
                int3 c = int3(${name}_cellular_wrap(cell.x + o.x, n.x), ${name}_cellular_wrap(cell.y + o.y, n.y),
                              ${name}_cellular_wrap(cell.z + o.z, n.z));
                float m = 0.0;
                for (int a = 0; a < ${dim}; ++a)
                    m = ${name}_cellular_fold(m, ${name}_cellular_position(table, n, c, a, jitter) + ((float)o[a] - f[a]),
                                              distance);
                if (m < b1) {
                    b2 = b1;
                    b1 = m;
                    nearest = c;
                } else if (m < b2) {
                    b2 = m;
                }
            }
            int next = ${dim} - 1;  // next offset, last axis fastest
            while (next >= 0 && o[next] == r) {
                o[next] = -r;
                --next;
            }
            if (next < 0) break;
            o[next] += 1;
        }
    }
    if (distance == ${NAME}_CELLULAR_EUCLIDEAN) {
        b1 = sqrt(b1);
        b2 = sqrt(b2);
    }
    return float3(b1, b2, ${name}_cellular_position(table, n, nearest, ${dim}, jitter));
}

// Cellular noise at p: cell_return NAME_CELLULAR_F1/F2/F2_MINUS_F1/VALUE, distance
// NAME_CELLULAR_EUCLIDEAN/MANHATTAN/CHEBYSHEV, jitter in [0, 1] (stabnoise's default: 1).
float ${name}_cellular(${texture} table, ${point} p, int cell_return, int distance, float jitter)
{
    float3 result = ${name}_cellular_search(table, p, distance, jitter);
    if (cell_return == ${NAME}_CELLULAR_F2_MINUS_F1) return result.y - result.x;
    if (cell_return == ${NAME}_CELLULAR_F1) return result.x;
    if (cell_return == ${NAME}_CELLULAR_F2) return result.y;
    return result.z;
}

#ifdef ${NAME}_TABLE
float ${name}_cellular(${point} p, int cell_return, int distance, float jitter)
{
    return ${name}_cellular(${NAME}_TABLE, p, cell_return, distance, jitter);
}
#endif
// ---- end of cellular noise ------------------------------------------------------------------------

#endif // ${NAME}_HLSL
