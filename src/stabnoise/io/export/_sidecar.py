"""The JSON sidecar of an export: what every sidecar says, what each format adds, and the JSON text.

The sidecar is the same for every format in its common part (shape, bounds, axis order, seed, measures,
evaluation, version, source metadata); a format adds its own entries through its record's ``sidecar``
(:mod:`stabnoise.io.export._registry`), made by the functions here: the image layout and encoding of
``png``/``exr``, the texture a shader format or ``web`` reads, the texture file of ``raw``/``dds``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from ..._validation import InputError, describe
from ..._version import __version__
from ...measures import measure
from ..atlas import atlas_layout
from ..osl import osl_texture_description
from ..textures import IMPORT_SETTINGS, texture_layout

_AXIS_ORDER = (
    "C order: the last axis varies fastest; point component k indexes table axis k; "
    "table value i sits at lattice coordinate i and the table wraps periodically"
)
_EVALUATION = (
    "quadratic B-spline: per axis m = ceil(p - 1/2), t = m - (p - 1/2), weights "
    "t^2/2, 1 - t^2/2 - (1-t)^2/2, (1-t)^2/2 on cells m-1, m, m+1 (mod size); tensor product"
)


@dataclasses.dataclass(frozen=True)
class ShaderTexture:
    """What a shader format calls the texture it reads the table from."""

    flat: str  # the texture type of 1D and 2D tables
    volume: str  # the texture type of 3D tables
    texel: str  # the texel format
    read: str  # the function that loads one texel


class _Format(Protocol):
    """What the sidecar reads of a format's record (:class:`~stabnoise.io.export._registry.ExportFormat`)."""

    @property
    def name(self) -> str: ...
    @property
    def own_dtype(self) -> bool: ...
    @property
    def binding_key(self) -> str | None: ...
    @property
    def sidecar(self) -> Callable[..., dict]: ...


def sidecar_document(
    record: _Format,
    table: np.ndarray,
    *,
    bounds: tuple[float, float],
    files: dict,
    metadata: dict | None,
    name: str | None,
    binding: tuple[int, int] | None,
) -> dict:
    """The sidecar of an export in the format `record` (see :func:`~stabnoise.io.export.export_metadata`)."""
    metadata = dict(metadata or {})
    lo, hi = bounds
    sidecar = {
        "format": record.name,
        "files": dict(files),
        "shape": list(table.shape),
        "dtype": str(table.dtype) if record.own_dtype else "float32",
        "byte_order": "little",
        "axis_order": _AXIS_ORDER,
        "bounds": [lo, hi],
        "seed": metadata.get("seed"),
        # a constant table has no measures (AC divides by its variance, 0) but is a table all the same
        "measures": None
        if np.ptp(table) == 0
        else measure(
            table, bounds=bounds, periodic=metadata.get("periodic"), band_limit=metadata.get("band_limit")
        ).as_dict(),
        "evaluation": _EVALUATION,
        "stabnoise_version": __version__,
        "source": metadata,
    }
    if name is not None:
        sidecar["name"] = name
    bound = None if binding is None else {record.binding_key or "set": binding[0], "binding": binding[1]}
    sidecar.update(record.sidecar(table.shape, bound))
    return sidecar


def no_entries(shape: Sequence[int], binding: Mapping[str, int] | None = None) -> dict:
    """A format that adds nothing to the common sidecar (``npy``, ``c``)."""
    return {}


def image_entries(shape: Sequence[int], binding: Mapping[str, int] | None = None, *, encoding: str) -> dict:
    """``png``/``exr``: the atlas layout of the image and how a pixel encodes a value."""
    return {"atlas": atlas_layout(shape), "encoding": encoding}


def file_texture_entries(shape: Sequence[int], binding: Mapping[str, int] | None = None) -> dict:
    """``raw``/``dds``: the texture's size, texel layout and the import settings engines need."""
    return {"texture": {**texture_layout(shape), "import_settings": IMPORT_SETTINGS}}


def osl_entries(shape: Sequence[int], binding: Mapping[str, int] | None = None) -> dict:
    """``osl``: the TIFF texture beside the shader, how the shader reads it and what a renderer must keep."""
    return {"texture": osl_texture_description(shape)}


def shader_texture_entries(
    shape: Sequence[int],
    binding: Mapping[str, int] | None = None,
    *,
    texture: ShaderTexture,
) -> dict:
    """How a shader export expects its ``.raw`` texture to be uploaded (and, if bound, where)."""
    if len(shape) == 3:
        target, size = texture.volume, {"width": shape[2], "height": shape[1], "depth": shape[0]}
    else:
        target, size = texture.flat, {"width": shape[-1], "height": shape[0] if len(shape) == 2 else 1}
    description = {
        "target": target,
        "internal_format": texture.texel,
        **size,
        "note": f"the last table axis runs along the texture width; read with {texture.read}, no filtering or mipmaps",
    }
    description.update(binding or {})
    return {"texture": description}


def json_text(document: object, *, name: str = "metadata") -> str:
    """`document` as indented JSON with sorted keys; a value JSON cannot hold is an InputError."""
    return json.dumps(plain_json(document, name), indent=2, sort_keys=True, allow_nan=False) + "\n"


def plain_json(value: object, where: str) -> Any:
    """`value` as plain JSON data (NumPy scalars and arrays, tuples and dataclasses converted).

    A number that is not finite (a measure of a table near the float range's ends) becomes ``null``:
    JSON has no NaN or infinity.
    """
    if isinstance(value, np.generic):
        value = value.item()
    elif isinstance(value, np.ndarray):
        value = value.tolist()
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = dataclasses.asdict(value)
    if value is None or isinstance(value, (str, bool, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        plain = {}
        for key, item in value.items():
            if not isinstance(key, (str, int)) or isinstance(key, bool):
                raise InputError(f"{where} has key {describe(key)}; keys must be text")
            plain[str(key)] = plain_json(item, f"{where}[{str(key)!r}]")
        return plain
    if isinstance(value, (list, tuple)):
        return [plain_json(item, f"{where}[{i}]") for i, item in enumerate(value)]
    raise InputError(
        f"{where} is {describe(value)} ({type(value).__name__}); it must be JSON data: text, numbers, "
        "booleans, None, lists and dicts"
    )
