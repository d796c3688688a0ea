"""Names the C and GLSL exports cannot take: keywords, reserved words and the built-ins next to them.

The export's ``name`` becomes a function (``name``) and the prefix of every other name (``name_table``,
``NAME_LO``, ...). The function name alone can collide with the languages: a keyword (``int``), a type
(``vec2``), a built-in or ``<math.h>`` function (``sin``, ``texture``), ``main``, or a name the exported
code itself uses (``value``, ``ceil``). Sources: the C99/C11/C23 and C++ keyword lists, the GLSL ES 3.00
and GLSL 3.30 specifications (keywords, reserved words, built-in functions) and the C standard's
``<math.h>`` with the POSIX additions.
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
C_MATH = frozenset(
    {f + suffix for f in _MATH_FUNCTIONS.split() for suffix in ("", "f", "l")}
) | _words("""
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


def reserved_reason(name: str, code_names: frozenset[str]) -> str | None:
    """Why `name` cannot be the exported function's name, or None if it can.

    `code_names` are the identifiers the exported code itself declares or calls.
    """
    if name == "main":
        return "the entry point of C programs and GLSL shaders"
    for words, reason in (
        (C_KEYWORDS, "a C (or C++) keyword"),
        (GLSL_KEYWORDS, "a GLSL keyword, type or reserved word"),
        (GLSL_BUILTINS, "a GLSL built-in function"),
        (C_MATH, "a <math.h> function or macro"),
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
