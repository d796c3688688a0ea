"""Render OSL shaders with Blender's Cycles (the ``bpy`` module) and read the pixels back, for the OSL tests.

Blender runs in a subprocess, in a Python that has ``bpy`` (PyPI's ``bpy`` is a Python 3.11 wheel that
pins its own numpy, so it lives in an environment of its own): ``$STABNOISE_BLENDER_PYTHON``, else the
test interpreter if it can import ``bpy``. The subprocess runs this file as a script; that part uses
only ``bpy``, numpy and the standard library.

The scene: a unit plane at z = 0 seen from above by an orthographic camera that frames it exactly, one
pixel per grid point, an emission shader whose colour is (column, row, quantity), Cycles on the CPU with
OSL, one sample and a box filter of 0.01 pixel (so each pixel is shaded once, at its centre give or
take 0.005 pixel), no bounces, no denoising, written as a float32 OpenEXR. The points do not come from
the hit position's exact value: ``grid_point.osl`` turns it into the pixel's column and row (floor) and
computes the point from those integers, so the shader is evaluated at exactly the points the test
asks for, and the column and row come back with every quantity to say where each pixel belongs.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import _tools

#: The test shader that maps a pixel to its grid point: Origin + Column * ColumnStep + Row * RowStep.
GRID_POINT_OSL = """\
shader grid_point(
    int Resolution = 32,
    vector Origin = vector(0.0),
    vector ColumnStep = vector(1.0, 0.0, 0.0),
    vector RowStep = vector(0.0, 1.0, 0.0),
    output point Point = point(0.0),
    output float Column = 0.0,
    output float Row = 0.0)
{
    point q = transform("object", P);  // the plane spans [-0.5, 0.5]^2 in object space
    Column = floor((q[0] + 0.5) * Resolution);
    Row = floor((0.5 - q[1]) * Resolution);
    Point = point(Origin + Column * ColumnStep + Row * RowStep);
}
"""


def blender_python() -> str | None:
    """A Python that can import ``bpy``, or None (found as ``tests/_tools.py`` says)."""
    return _tools.path("blender-python")


#: Why the Blender tests skip when there is no such Python.
MISSING = _tools.TOOLS["blender-python"].missing


def render(
    folder: Path,
    shader: Path,
    *,
    inputs: dict,
    outputs: list[str],
    origin,
    column_step,
    row_step,
    resolution: int = 32,
    cwd: Path | None = None,
):
    """Render `shader` (an OSL file with its point input ``Vector``) once per output; the pixels back.

    Parameters
    ----------
    outputs : list of str
        Output socket names of the shader, with ``.0``/``.1``/``.2`` for a vector component
        (``"Gradient.1"``).
    cwd : Path, optional
        Blender's working directory (where relative texture names are looked up).

    Returns
    -------
    (ndarray, ndarray, dict)
        The columns and rows (integers, shape (resolution**2,)), a dict output → values at those
        pixels (float32 from the EXR).
    """
    import numpy as np

    job = {
        "shader": str(shader),
        "grid_point": str(folder / "grid_point.osl"),
        "inputs": inputs,
        "outputs": outputs,
        "origin": list(origin),
        "column_step": list(column_step),
        "row_step": list(row_step),
        "resolution": resolution,
        "folder": str(folder),
    }
    (folder / "grid_point.osl").write_text(GRID_POINT_OSL)
    (folder / "job.json").write_text(json.dumps(job))
    result = subprocess.run(
        [blender_python(), __file__, str(folder / "job.json")], capture_output=True, text=True, timeout=600, cwd=cwd
    )
    if result.returncode != 0:
        raise AssertionError(f"Blender failed ({result.returncode}):\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}")
    pixels = np.load(folder / "pixels.npy")  # (outputs, pixels, RGB)
    columns, rows = pixels[0, :, 0], pixels[0, :, 1]
    for k in range(len(outputs)):  # every render hit the same pixels at the same places
        assert np.array_equal(pixels[k, :, :2], pixels[0, :, :2])
    assert np.array_equal(columns, np.round(columns)) and np.array_equal(rows, np.round(rows))
    assert sorted(zip(columns, rows)) == [(c, r) for c in range(resolution) for r in range(resolution)]
    return columns.astype(int), rows.astype(int), {name: pixels[k, :, 2] for k, name in enumerate(outputs)}


def compile_osl(folder: Path, shaders: list[Path]) -> None:
    """Compile each of `shaders` with Blender's OSL compiler; an AssertionError with oslc's messages if one fails."""
    (folder / "compile.json").write_text(json.dumps({"compile": [str(path) for path in shaders]}))
    result = subprocess.run(
        [blender_python(), __file__, str(folder / "compile.json")], capture_output=True, text=True, timeout=600
    )
    if result.returncode != 0:
        raise AssertionError(f"oslc failed ({result.returncode}):\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}")


# --- the part that runs inside Blender --------------------------------------------------------------


def _script_node(nodes, path: str, report):
    import _cycles
    import bpy  # noqa: F401 - _cycles needs bpy loaded
    from cycles import osl

    compiled = path[: -len(".osl")] + ".oso"
    if not _cycles.osl_compile(path, compiled):
        raise SystemExit(f"oslc failed on {path}")
    node = nodes.new("ShaderNodeScript")
    node.mode = "EXTERNAL"
    node.filepath = path
    if not osl.update_script_node(node, report):
        raise SystemExit(f"cannot read the sockets of {path}")
    return node


def _blender_main(job_file: str) -> None:
    import bpy
    import numpy as np

    job = json.loads(Path(job_file).read_text())
    if "compile" in job:
        import _cycles

        failed = [path for path in job["compile"] if not _cycles.osl_compile(path, path[: -len(".osl")] + ".oso")]
        raise SystemExit(f"oslc failed on {failed}" if failed else 0)
    folder, n = Path(job["folder"]), job["resolution"]

    def report(kind, message):
        print(kind, message, file=sys.stderr)

    bpy.ops.wm.read_factory_settings(use_empty=True)  # (this resets sys.path)
    # oslquery, which cycles.osl.update_script_node imports, sits in Blender's own site-packages
    sys.path.append(str(Path(bpy.utils.system_resource("PYTHON")) / "lib" / "python3.11" / "site-packages"))
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.shading_system = True  # OSL
    scene.cycles.samples = 1
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.use_denoising = False
    scene.cycles.pixel_filter_type = "BOX"
    scene.cycles.filter_width = 0.01
    scene.cycles.max_bounces = 0
    scene.render.resolution_x = scene.render.resolution_y = n
    scene.render.resolution_percentage = 100
    scene.render.dither_intensity = 0.0
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.image_settings.exr_codec = "ZIP"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"

    mesh = bpy.data.meshes.new("plane")
    mesh.from_pydata([(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0)], [], [(0, 1, 2, 3)])
    plane = bpy.data.objects.new("plane", mesh)
    scene.collection.objects.link(plane)
    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 1.0
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (0.0, 0.0, 1.0)  # looking down -z, +y up in the image
    scene.collection.objects.link(camera)
    scene.camera = camera

    material = bpy.data.materials.new("noise")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 1.0
    links.new(emission.outputs["Emission"], output.inputs["Surface"])
    points = _script_node(nodes, job["grid_point"], report)
    points.inputs["Resolution"].default_value = n
    for socket in ("Origin", "ColumnStep", "RowStep"):
        points.inputs[socket].default_value = job[
            {"Origin": "origin", "ColumnStep": "column_step", "RowStep": "row_step"}[socket]
        ]
    noise = _script_node(nodes, job["shader"], report)
    links.new(points.outputs["Point"], noise.inputs["Vector"])
    for socket, value in job["inputs"].items():
        noise.inputs[socket].default_value = value
    combine = nodes.new("ShaderNodeCombineXYZ")
    links.new(points.outputs["Column"], combine.inputs["X"])
    links.new(points.outputs["Row"], combine.inputs["Y"])
    links.new(combine.outputs["Vector"], emission.inputs["Color"])
    mesh.materials.append(material)

    renders = []
    for k, name in enumerate(job["outputs"]):
        socket, _, component = name.partition(".")
        if component:
            separate = nodes.new("ShaderNodeSeparateXYZ")
            links.new(noise.outputs[socket], separate.inputs["Vector"])
            links.new(separate.outputs["XYZ"[int(component)]], combine.inputs["Z"])
        else:
            links.new(noise.outputs[socket], combine.inputs["Z"])
        scene.render.filepath = str(folder / f"render_{k}.exr")
        bpy.ops.render.render(write_still=True)
        image = bpy.data.images.load(scene.render.filepath)
        image.colorspace_settings.name = "Non-Color"
        pixels = np.empty(n * n * image.channels, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        renders.append(pixels.reshape(n * n, image.channels)[:, :3])
    np.save(folder / "pixels.npy", np.stack(renders))


if __name__ == "__main__":
    _blender_main(sys.argv[1])
