"""Files: tables (``.npy``/``.npz``), images, exports for C and shaders, and safe writing of all of them.

Big fields (the ``big`` extra): :mod:`~stabnoise.io.zarr_store` (Zarr v3 stores) and
:mod:`~stabnoise.io.tiff` (tiled BigTIFF) write a grid's blocks as they are computed on a
:mod:`~stabnoise.io.schedulers` scheduler (dask's threads or processes, or a dask.distributed cluster).
"""
