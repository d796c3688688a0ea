"""Names the code exports cannot take: keywords, reserved words and the built-ins of C, GLSL, HLSL and WGSL.

The export's ``name`` becomes a function (``name``) and the prefix of every other name (``name_table``,
``NAME_LO``, ...). The function name alone can collide with the languages: a keyword (``int``), a type
(``vec2``), a built-in or ``<math.h>`` function (``sin``, ``texture``), ``main``, or a name the exported
code itself uses (``value``, ``ceil``). One name serves every language, so a name is refused if any of
them refuses it. Sources: the C99/C11/C23 and C++ keyword lists, the GLSL ES 3.00 and GLSL 3.30
specifications (keywords, reserved words, built-in functions), the C standard's ``<math.h>`` with the
POSIX additions, Microsoft's HLSL reference (keywords, reserved words, intrinsic functions, types) and
the WGSL specification (keywords, reserved words, predeclared types and built-in functions).
"""

from __future__ import annotations

__all__ = ["reserved_reason"]


def _words(text: str) -> frozenset[str]:
    return frozenset(text.split())


C_KEYWORDS = _words("""
    auto break case char const continue default do double else enum extern float for goto if inline int
    long register restrict return short signed sizeof static struct switch typedef union unsigned void
    volatile while alignas alignof bool true false nullptr static_assert thread_local typeof typeof_unqual
    constexpr
    asm catch class const_cast decltype delete dynamic_cast explicit export friend mutable namespace new
    noexcept operator private protected public reinterpret_cast static_cast template this throw try typeid
    typename using virtual wchar_t char8_t char16_t char32_t concept requires consteval constinit co_await
    co_return co_yield and and_eq bitand bitor compl not not_eq or or_eq xor xor_eq
""")

_MATH_FUNCTIONS = """
    acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 exp10 frexp ilogb
    ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc lgamma tgamma
    ceil floor nearbyint rint lrint llrint round lround llround trunc fmod remainder remquo copysign nan
    nextafter nexttoward fdim fmax fmin fma j0 j1 jn y0 y1 yn gamma drem significand finite scalb sincos
"""
C_MATH = frozenset({f + suffix for f in _MATH_FUNCTIONS.split() for suffix in ("", "f", "l")}) | _words("""
    isnan isinf isfinite isnormal fpclassify signbit isgreater isgreaterequal isless islessequal
    islessgreater isunordered signgam float_t double_t HUGE_VAL HUGE_VALF HUGE_VALL INFINITY NAN
    NULL EOF errno assert offsetof
""")

GLSL_KEYWORDS = _words("""
    attribute const uniform varying buffer shared coherent volatile restrict readonly writeonly layout
    centroid flat smooth noperspective patch sample subroutine break continue do for while switch case
    default if else in out inout float double int void bool true false invariant precise discard return
    lowp mediump highp precision struct uint atomic_uint
    mat2 mat3 mat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3 mat4x4
    dmat2 dmat3 dmat4 dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2 dmat4x3 dmat4x4
    vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 uvec2 uvec3 uvec4 dvec2 dvec3 dvec4
    sampler1D sampler2D sampler3D samplerCube sampler1DShadow sampler2DShadow samplerCubeShadow
    sampler1DArray sampler2DArray sampler1DArrayShadow sampler2DArrayShadow isampler1D isampler2D
    isampler3D isamplerCube isampler1DArray isampler2DArray usampler1D usampler2D usampler3D usamplerCube
    usampler1DArray usampler2DArray sampler2DRect sampler2DRectShadow isampler2DRect usampler2DRect
    samplerBuffer isamplerBuffer usamplerBuffer sampler2DMS isampler2DMS usampler2DMS sampler2DMSArray
    isampler2DMSArray usampler2DMSArray samplerCubeArray samplerCubeArrayShadow isamplerCubeArray
    usamplerCubeArray sampler3DRect samplerExternalOES
    common partition active asm class union enum typedef template this resource goto inline noinline
    public static extern external interface long short half fixed unsigned superp input output hvec2
    hvec3 hvec4 fvec2 fvec3 fvec4 filter sizeof cast namespace using
""")

GLSL_BUILTINS = _words("""
    radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2 log2
    sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix step
    smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma frexp ldexp
    packSnorm2x16 unpackSnorm2x16 packUnorm2x16 unpackUnorm2x16 packHalf2x16 unpackHalf2x16
    packUnorm4x8 packSnorm4x8 unpackUnorm4x8 unpackSnorm4x8 packDouble2x32 unpackDouble2x32
    length distance dot cross normalize faceforward reflect refract matrixCompMult outerProduct
    transpose determinant inverse lessThan lessThanEqual greaterThan greaterThanEqual equal notEqual any
    all not textureSize texture textureProj textureLod textureOffset texelFetch texelFetchOffset
    textureProjOffset textureLodOffset textureProjLod textureProjLodOffset textureGrad textureGradOffset
    textureProjGrad textureProjGradOffset textureGather textureGatherOffset textureQueryLod
    texture1D texture1DProj texture1DLod texture1DProjLod texture2D texture2DProj texture2DLod
    texture2DProjLod texture3D texture3DProj texture3DLod texture3DProjLod textureCube textureCubeLod
    shadow1D shadow2D shadow1DProj shadow2DProj shadow1DLod shadow2DLod shadow1DProjLod shadow2DProjLod
    dFdx dFdy fwidth noise1 noise2 noise3 noise4 EmitVertex EndPrimitive barrier bitfieldExtract
    bitfieldInsert bitfieldReverse bitCount findLSB findMSB uaddCarry usubBorrow umulExtended imulExtended
""")


_HLSL_SCALARS = (
    "bool",
    "int",
    "uint",
    "dword",
    "half",
    "float",
    "double",
    "min16float",
    "min10float",
    "min16int",
    "min12int",
    "min16uint",
    "int16_t",
    "uint16_t",
    "float16_t",
    "int64_t",
    "uint64_t",
)
HLSL_KEYWORDS = frozenset(
    {f"{t}{n}" for t in _HLSL_SCALARS for n in "1234"}
    | {f"{t}{r}x{c}" for t in _HLSL_SCALARS for r in "1234" for c in "1234"}
) | _words("""
    AppendStructuredBuffer asm asm_fragment BlendState bool break Buffer ByteAddressBuffer case cbuffer
    centroid class column_major compile compile_fragment CompileShader const continue ComputeShader
    ConsumeStructuredBuffer default DepthStencilState DepthStencilView discard do double DomainShader dword
    else export extern false float for fxgroup GeometryShader groupshared half HullShader if in inline
    inout InputPatch int interface line lineadj linear LineStream matrix min16float min10float min16int
    min12int min16uint namespace nointerpolation noperspective NULL out OutputPatch packoffset pass
    pixelfragment PixelShader point PointStream precise RasterizerState RenderTargetView return register
    row_major RWBuffer RWByteAddressBuffer RWStructuredBuffer RWTexture1D RWTexture1DArray RWTexture2D
    RWTexture2DArray RWTexture3D sample sampler SamplerState SamplerComparisonState shared snorm stateblock
    stateblock_state static string struct switch StructuredBuffer tbuffer technique technique10 technique11
    texture Texture1D Texture1DArray Texture2D Texture2DArray Texture2DMS Texture2DMSArray Texture3D
    TextureCube TextureCubeArray true typedef triangle triangleadj TriangleStream uint uniform unorm
    unsigned vector vertexfragment VertexShader void volatile while globallycoherent uint16_t int16_t
    float16_t ConstantBuffer RaytracingAccelerationStructure
    auto catch char const_cast delete dynamic_cast enum explicit friend goto long mutable new operator
    private protected public reinterpret_cast short signed sizeof static_cast template this throw try
    typename union using virtual
""")

HLSL_BUILTINS = _words("""
    abort abs acos all AllMemoryBarrier AllMemoryBarrierWithGroupSync any asdouble asfloat asin asint asuint
    atan atan2 ceil CheckAccessFullyMapped clamp clip cos cosh countbits cross D3DCOLORtoUBYTE4 ddx
    ddx_coarse ddx_fine ddy ddy_coarse ddy_fine degrees determinant DeviceMemoryBarrier
    DeviceMemoryBarrierWithGroupSync distance dot dst errorf EvaluateAttributeAtCentroid
    EvaluateAttributeAtSample EvaluateAttributeSnapped exp exp2 f16tof32 f32tof16 faceforward firstbithigh
    firstbitlow floor fma fmod frac frexp fwidth GetRenderTargetSampleCount GetRenderTargetSamplePosition
    GroupMemoryBarrier GroupMemoryBarrierWithGroupSync InterlockedAdd InterlockedAnd
    InterlockedCompareExchange InterlockedCompareStore InterlockedExchange InterlockedMax InterlockedMin
    InterlockedOr InterlockedXor isfinite isinf isnan ldexp length lerp lit log log10 log2 mad max min modf
    msad4 mul noise normalize pow printf Process2DQuadTessFactorsAvg Process2DQuadTessFactorsMax
    Process2DQuadTessFactorsMin ProcessIsolineTessFactors ProcessQuadTessFactorsAvg ProcessQuadTessFactorsMax
    ProcessQuadTessFactorsMin ProcessTriTessFactorsAvg ProcessTriTessFactorsMax ProcessTriTessFactorsMin
    radians rcp reflect refract reversebits round rsqrt saturate sign sin sincos sinh smoothstep sqrt step
    tan tanh tex1D tex1Dbias tex1Dgrad tex1Dlod tex1Dproj tex2D tex2Dbias tex2Dgrad tex2Dlod tex2Dproj tex3D
    tex3Dbias tex3Dgrad tex3Dlod tex3Dproj texCUBE texCUBEbias texCUBEgrad texCUBElod texCUBEproj transpose
    trunc WaveActiveAllEqual WaveActiveAllTrue WaveActiveAnyTrue WaveActiveBallot WaveActiveBitAnd
    WaveActiveBitOr WaveActiveBitXor WaveActiveCountBits WaveActiveMax WaveActiveMin WaveActiveProduct
    WaveActiveSum WaveGetLaneCount WaveGetLaneIndex WaveIsFirstLane WavePrefixCountBits WavePrefixProduct
    WavePrefixSum WaveReadLaneAt WaveReadLaneFirst NonUniformResourceIndex Load Sample SampleLevel
    GetDimensions
""")

WGSL_KEYWORDS = _words("""
    alias break case const const_assert continue continuing default diagnostic discard else enable false fn
    for if let loop override requires return struct switch true var while
    NULL Self abstract active alignas alignof as asm asm_fragment async attribute auto await become
    binding_array cast catch class co_await co_return co_yield coherent column_major common compile
    compile_fragment concept const_cast consteval constexpr constinit crate debugger decltype delete demote
    demote_to_helper do dynamic_cast enum explicit export extends extern external fallthrough filter final
    finally friend from fxgroup get goto groupshared highp impl implements import inline instanceof interface
    layout lowp macro macro_rules match mediump meta mod module move mut mutable namespace new nil noexcept
    noinline nointerpolation noperspective null nullptr of operator package packoffset partition pass patch
    pixelfragment precise precision premerge priv protected pub public readonly ref regardless register
    reinterpret_cast require resource restrict self set shared sizeof smooth snorm static static_assert
    static_cast std subroutine super target template this thread_local throw trait try type typedef typeid
    typename typeof union unless unorm unsafe unsized use using varying virtual volatile wgsl where with
    writeonly yield
""")

WGSL_BUILTINS = frozenset(
    {f"{v}{n}{s}" for v in ("vec",) for n in "234" for s in ("", "f", "h", "i", "u")}
    | {f"mat{r}x{c}{s}" for r in "234" for c in "234" for s in ("", "f", "h")}
) | _words("""
    bool f16 f32 i32 u32 array atomic ptr sampler sampler_comparison texture_1d texture_2d texture_2d_array
    texture_3d texture_cube texture_cube_array texture_multisampled_2d texture_depth_multisampled_2d
    texture_external texture_storage_1d texture_storage_2d texture_storage_2d_array texture_storage_3d
    texture_depth_2d texture_depth_2d_array texture_depth_cube texture_depth_cube_array
    bitcast all any select arrayLength abs acos acosh asin asinh atan atanh atan2 ceil clamp cos cosh
    countLeadingZeros countOneBits countTrailingZeros cross degrees determinant distance dot dot4U8Packed
    dot4I8Packed exp exp2 extractBits faceForward firstLeadingBit firstTrailingBit floor fma fract frexp
    insertBits inverseSqrt ldexp length log log2 max min mix modf normalize pow quantizeToF16 radians reflect
    refract reverseBits round saturate sign sin sinh smoothstep sqrt step tan tanh transpose trunc
    dpdx dpdxCoarse dpdxFine dpdy dpdyCoarse dpdyFine fwidth fwidthCoarse fwidthFine textureDimensions
    textureGather textureGatherCompare textureLoad textureNumLayers textureNumLevels textureNumSamples
    textureSample textureSampleBias textureSampleCompare textureSampleCompareLevel textureSampleGrad
    textureSampleLevel textureSampleBaseClampToEdge textureStore atomicLoad atomicStore atomicAdd atomicSub
    atomicMax atomicMin atomicAnd atomicOr atomicXor atomicExchange atomicCompareExchangeWeak pack4x8snorm
    pack4x8unorm pack4xI8 pack4xU8 pack4xI8Clamp pack4xU8Clamp pack2x16snorm pack2x16unorm pack2x16float
    unpack4x8snorm unpack4x8unorm unpack4xI8 unpack4xU8 unpack2x16snorm unpack2x16unorm unpack2x16float
    storageBarrier textureBarrier workgroupBarrier workgroupUniformLoad subgroupAdd subgroupBallot
    subgroupBroadcast read write read_write function private workgroup uniform storage handle
""")


def reserved_reason(name: str, code_names: frozenset[str]) -> str | None:
    """Why `name` cannot be the exported function's name, or None if it can.

    `code_names` are the identifiers the exported code itself declares or calls.
    """
    if name == "main":
        return "the entry point of C programs and of GLSL shaders (and the usual one of HLSL and WGSL)"
    for words, reason in (
        (C_KEYWORDS, "a C (or C++) keyword"),
        (GLSL_KEYWORDS, "a GLSL keyword, type or reserved word"),
        (GLSL_BUILTINS, "a GLSL built-in function"),
        (C_MATH, "a <math.h> function or macro"),
        (HLSL_KEYWORDS, "an HLSL keyword, type or reserved word"),
        (HLSL_BUILTINS, "an HLSL intrinsic function"),
        (WGSL_KEYWORDS, "a WGSL keyword or reserved word"),
        (WGSL_BUILTINS, "a WGSL predeclared type or built-in function"),
        (code_names, "a name the exported code uses itself"),
    ):
        if name in words:
            return reason
    if name.lower() == "gl" or name.lower().startswith("gl_"):
        return "reserved in GLSL (names gl_* are the language's)"
    if name.startswith("_"):
        return "reserved in C (names starting with '_' are the implementation's)"
    if "__" in name:
        return "reserved in GLSL (names containing '__' are the language's)"
    return None
