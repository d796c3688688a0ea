"""The files of the code exports: ``c``, ``glsl``, ``glsl-vulkan``, ``hlsl``, ``wgsl``, ``osl`` and ``web``.

Each ``*_files`` function is the writer of one format's record (:mod:`stabnoise.io.export._registry`):
given the export, it makes the source at once (so that a source that cannot be made fails before any
file is written) and returns, per role of a file (``"shader"``, ``"texture"``, ...), the function that
writes that file to a path. The source comes from :mod:`stabnoise.io.code` and :mod:`stabnoise.io.osl`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from ..._validation import InputError
from ..code import c_header, glsl_source, hlsl_source, wgsl_source
from ..osl import osl_source
from . import _binary

if TYPE_CHECKING:
    from ._binary import Export, Writers

#: The web page's files (copied from templates/web), in the order the web export lists them.
WEB_PAGE = ("index.html", "stabnoise.js")
#: The file name of the GLSL export the web page renders.
WEB_SHADER = "stabnoise.glsl"


def write_text(path: Path, text: str) -> None:
    """`text` as UTF-8 with ``\\n`` line ends."""
    with open(path, "w", encoding="utf-8", newline="\n") as stream:
        stream.write(text)


def write_page_file(path: Path, file_name: str) -> None:
    """A file of the web page, copied from the templates."""
    path.write_bytes((resources.files("stabnoise.io") / "templates" / "web" / file_name).read_bytes())


def _source_options(job: Export) -> dict:
    return {"bounds": job.bounds, "name": job.name, "metadata": job.metadata, "texture_file": job.paths["texture"].name}


def _shader_files(job: Export, shader: str) -> Writers:
    """The shader source and its float32 texture beside it."""
    return {"shader": lambda path: write_text(path, shader), "texture": lambda path: _binary.write_raw(path, job.table)}


def c_files(job: Export) -> Writers:
    """``c``: the header holding the values."""
    # the export of a format with code has a name: None is only that of a format without code
    header = c_header(job.table, bounds=job.bounds, name=job.name, metadata=job.metadata)  # type: ignore[arg-type]
    return {"data": lambda path: write_text(path, header)}


def glsl_files(job: Export) -> Writers:
    """``glsl``: the GLSL ES 3.00 / 3.30 snippet and its texture."""
    return _shader_files(job, glsl_source(job.table, **_source_options(job)))


def glsl_vulkan_files(job: Export) -> Writers:
    """``glsl-vulkan``: the Vulkan GLSL snippet (``layout(set, binding)``) and its texture."""
    # the export of a format with a texture binding has its group and binding (None only without one)
    shader = glsl_source(
        job.table,
        vulkan=True,
        group=job.group,  # type: ignore[arg-type]
        binding=job.binding,  # type: ignore[arg-type]
        **_source_options(job),
    )
    return _shader_files(job, shader)


def hlsl_files(job: Export) -> Writers:
    """``hlsl``: the HLSL include and its texture."""
    return _shader_files(job, hlsl_source(job.table, **_source_options(job)))


def wgsl_files(job: Export) -> Writers:
    """``wgsl``: the WGSL module (``@group @binding``) and its texture."""
    # the export of a format with a texture binding has its group and binding (None only without one)
    return _shader_files(job, wgsl_source(job.table, group=job.group, binding=job.binding, **_source_options(job)))  # type: ignore[arg-type]


def osl_files(job: Export) -> Writers:
    """``osl``: the OSL shader and function file and its float32 TIFF texture."""
    shader = osl_source(job.table, **_source_options(job))
    return {
        "shader": lambda path: write_text(path, shader),
        "texture": lambda path: _binary.write_tiff(path, job.table),
    }


def web_files(job: Export) -> Writers:
    """``web``: the page, its script, and the ``glsl`` export they render."""
    page, script = WEB_PAGE
    return {
        "page": lambda path: write_page_file(path, page),
        "script": lambda path: write_page_file(path, script),
        **glsl_files(job),
    }


@contextlib.contextmanager
def web_folder(folder: Path) -> Iterator[None]:
    """The output folder of a ``web`` export: created if missing, and removed again if the export fails."""
    if folder.is_dir():
        yield
        return
    if folder.exists():
        raise InputError(f"output {str(folder)!r} is a file; format 'web' writes a folder")
    if not folder.parent.is_dir():
        raise InputError(f"output {str(folder)!r}: folder {str(folder.parent)!r} does not exist")
    folder.mkdir()
    try:
        yield
    except BaseException:
        with contextlib.suppress(OSError):
            folder.rmdir()
        raise
