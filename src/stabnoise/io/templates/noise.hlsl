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

#endif // ${NAME}_HLSL
