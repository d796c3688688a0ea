"""Run an exported shader's functions as a compute shader on a software Vulkan device, through wgpu.

The test drivers (WGSL, Vulkan GLSL, HLSL) call ``NAME(p)``, ``NAME_fbm`` with the default and with
other options and ``NAME_gradient(p)`` for every point of a storage buffer and write, per point, two
``vec4``: ``(value, fbm with the defaults, fbm(p, FBM_OCTAVES_B, FBM_LACUNARITY_B, FBM_GAIN_B), 0)`` and
the gradient padded with zeros. :func:`run_compute` binds the table as an ``r32float`` texture at the
group/binding the export was given and the points and results at group 0, bindings 0 and 1.

wgpu (``pip install wgpu``) runs on Mesa's lavapipe (Debian's ``mesa-vulkan-drivers``), a CPU Vulkan
device, when no GPU is present; :func:`device` says why it cannot run otherwise.
"""

from __future__ import annotations

import functools
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

import _tools

#: Mesa's CPU Vulkan driver (Debian's mesa-vulkan-drivers), chosen when the environment names none.
LAVAPIPE = Path("/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
#: The fBm options the drivers pass besides the defaults (an odd number of bands, another ratio and gain).
OTHER_FBM = (3, 1.9, 0.6)
WORKGROUP = 64

GLSLANG = _tools.path("glslang")


@functools.cache
def device():
    """The wgpu device (lavapipe where no other Vulkan driver is named), or the reason there is none."""
    if LAVAPIPE.exists():
        os.environ.setdefault("VK_ICD_FILENAMES", str(LAVAPIPE))
    os.environ.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="xdg-"))
    try:
        import wgpu
    except ImportError:
        return "wgpu not found (pip install wgpu)"
    try:
        adapter = wgpu.gpu.request_adapter_sync(power_preference="high-performance")
        return adapter.request_device_sync()
    except Exception as error:  # no Vulkan driver: say which package brings one
        return f"a wgpu adapter not found ({error}); install Mesa's lavapipe (Debian package mesa-vulkan-drivers)"


def _swizzle(dim: int) -> str:
    return {1: "x", 2: "xy", 3: "xyz"}[dim]


def _padded(dim: int, vector: str, language: str) -> str:
    """A `dim`-component `vector` as a 4-component vector padded with zeros."""
    four = {"wgsl": "vec4<f32>", "glsl": "vec4", "hlsl": "float4"}[language]
    zeros = ", ".join(["0.0"] * (4 - dim))
    return f"{four}({vector}, {zeros})"


def wgsl_driver(module: str, dim: int, name: str = "stabnoise") -> str:
    """A compute entry point ``main`` after the exported WGSL `module`."""
    octaves, lacunarity, gain = OTHER_FBM
    upper = name.upper()
    return (
        module
        + f"""
@group(0) @binding(0) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size({WORKGROUP})
fn main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if (i >= arrayLength(&points)) {{ return; }}
    let p = points[i].{_swizzle(dim)};
    let fbm = {name}_fbm(p, {upper}_FBM_OCTAVES, {upper}_FBM_LACUNARITY, {upper}_FBM_GAIN);
    results[2u * i] = vec4<f32>({name}(p), fbm, {name}_fbm(p, {octaves}, {lacunarity}, {gain}), 0.0);
    results[2u * i + 1u] = {_padded(dim, f"{name}_gradient(p)", "wgsl")};
}}
"""
    )


def glsl_driver(snippet: str, dim: int, name: str = "stabnoise") -> str:
    """A Vulkan GLSL compute shader (``#version 450``) around the exported `snippet`."""
    octaves, lacunarity, gain = OTHER_FBM
    return f"""#version 450
{snippet}
layout(local_size_x = {WORKGROUP}) in;
layout(std430, set = 0, binding = 0) readonly buffer Points {{ vec4 points[]; }};
layout(std430, set = 0, binding = 1) buffer Results {{ vec4 results[]; }};

void main()
{{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(points.length())) return;
    {("float", "vec2", "vec3")[dim - 1]} p = points[i].{_swizzle(dim)};
    results[2u * i] = vec4({name}(p), {name}_fbm(p), {name}_fbm(p, {octaves}, {lacunarity}, {gain}), 0.0);
    results[2u * i + 1u] = {_padded(dim, f"{name}_gradient(p)", "glsl")};
}}
"""


def hlsl_driver(include: str, dim: int, group: int, binding: int, name: str = "stabnoise") -> str:
    """An HLSL compute shader ``main`` around the exported `include`, reading the table as a named global.

    The texture is declared by the driver, as a Unity or Unreal shader does, and handed to the include's
    functions through ``NAME_TABLE``; both ways of calling them (with and without the texture) are used.
    """
    octaves, lacunarity, gain = OTHER_FBM
    texture = "Texture3D<float>" if dim == 3 else "Texture2D<float>"
    point = ("float", "float2", "float3")[dim - 1]
    return f"""[[vk::binding({binding}, {group})]] {texture} noise_texture;
#define {name.upper()}_TABLE noise_texture
{include}
[[vk::binding(0, 0)]] StructuredBuffer<float4> points;
[[vk::binding(1, 0)]] RWStructuredBuffer<float4> results;

[numthreads({WORKGROUP}, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{{
    uint count, stride;
    points.GetDimensions(count, stride);
    uint i = id.x;
    if (i >= count) return;
    {point} p = points[i].{_swizzle(dim)};
    results[2 * i] = float4({name}(noise_texture, p), {name}_fbm(p),
                            {name}_fbm(noise_texture, p, {octaves}, {lacunarity}, {gain}), 0.0);
    results[2 * i + 1] = {_padded(dim, f"{name}_gradient(p)", "hlsl")};
}}
"""


def spirv(source: str, folder: Path, *, hlsl: bool) -> bytes:
    """`source` compiled to SPIR-V by glslangValidator (its HLSL front end when `hlsl`); the module's bytes."""
    path = folder / ("driver.hlsl" if hlsl else "driver.comp")
    path.write_text(source)
    output = folder / "driver.spv"
    command = [GLSLANG, "-V", "-o", str(output), str(path)]
    if hlsl:
        command[1:1] = ["-D", "-S", "comp", "-e", "main"]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed:\n{done.stdout}{done.stderr}")
    return output.read_bytes()


def run_compute(shader, table, points, *, group: int, binding: int, raw: bool = False):
    """Run a driver (WGSL text or SPIR-V bytes) on `points` with `table` bound; (value, fbm, fbm_other), gradient.

    Returns the (N, 3) values and fBms and the (N, dim) gradients the shader wrote; with `raw`, all the
    (N, 8) floats it wrote (two vec4 per point) instead.
    """
    import wgpu

    gpu = device()
    table = np.ascontiguousarray(table, dtype="<f4")
    dim = table.ndim
    width = table.shape[-1]
    height = table.shape[-2] if dim >= 2 else 1
    depth = table.shape[0] if dim == 3 else 1
    texture = gpu.create_texture(
        size=(width, height, depth),
        format=wgpu.TextureFormat.r32float,
        dimension="3d" if dim == 3 else "2d",
        usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST,
    )
    gpu.queue.write_texture(
        {"texture": texture, "mip_level": 0, "origin": (0, 0, 0)},
        table.tobytes(),
        {"offset": 0, "bytes_per_row": width * 4, "rows_per_image": height},
        (width, height, depth),
    )
    flat = np.zeros((len(points), 4), dtype="<f4")
    flat[:, :dim] = points
    inputs = gpu.create_buffer_with_data(data=flat.tobytes(), usage=wgpu.BufferUsage.STORAGE)
    results = gpu.create_buffer(size=flat.nbytes * 2, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
    module = gpu.create_shader_module(code=shader)
    pipeline = gpu.create_compute_pipeline(layout="auto", compute={"module": module, "entry_point": "main"})
    groups = {
        0: [{"binding": 0, "resource": {"buffer": inputs}}, {"binding": 1, "resource": {"buffer": results}}],
    }
    groups.setdefault(group, []).append({"binding": binding, "resource": texture.create_view()})
    bind_groups = {  # a group between the used ones is bound empty
        index: gpu.create_bind_group(layout=pipeline.get_bind_group_layout(index), entries=groups.get(index, []))
        for index in range(max(groups) + 1)
    }
    encoder = gpu.create_command_encoder()
    compute = encoder.begin_compute_pass()
    compute.set_pipeline(pipeline)
    for index, bind_group in bind_groups.items():
        compute.set_bind_group(index, bind_group)
    compute.dispatch_workgroups(-(-len(points) // WORKGROUP), 1, 1)
    compute.end()
    gpu.queue.submit([encoder.finish()])
    out = np.frombuffer(gpu.queue.read_buffer(results), dtype="<f4").reshape(len(points), 2, 4)
    if raw:
        return out.reshape(len(points), 8).astype(np.float64)
    return out[:, 0, :3].astype(np.float64), out[:, 1, :dim].astype(np.float64)
