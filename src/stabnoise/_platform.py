"""What the numerical code runs on: loading the libraries the stabilizer uses, and what identifies them.

A stabilized table depends on the last bits of FFTs, sums and BLAS products, and those depend on more
than the numpy and scipy versions: numpy dispatches its loops to the instruction sets of the processor
it runs on, and OpenBLAS picks a core (Haswell, SkylakeX, Neoverse, ...) per processor. Two machines
with the same versions can therefore make different tables from one seed (within rounding at every
step, which sends the optimizer's rank steps down another path), with the same measures.
:func:`kernel_identity` records what tells them apart; a table is reproducible bit for bit where it
matches.
"""

from __future__ import annotations

from typing import Any

__all__ = ["kernel_identity", "load_optimizer_libraries"]


def load_optimizer_libraries() -> None:
    """Import every module whose compiled code, and whose BLAS, the stabilizer's optimizers use.

    A thread-pool limit (threadpoolctl) reaches only the libraries loaded when it starts: scipy's
    BLAS, loaded by the first import of its optimizers or its linear algebra, would run a fresh
    process's first stabilization on every core. Importing them first puts every BLAS under the limit.
    """
    import scipy.fft  # noqa: F401  (the imports are the point: they load the libraries)
    import scipy.linalg  # noqa: F401
    import scipy.optimize  # noqa: F401
    import scipy.sparse.linalg  # noqa: F401


def _numpy_simd() -> dict[str, list[str]]:
    """The instruction sets numpy's loops use here: its build's baseline and those it dispatches to."""
    try:
        from numpy._core import _multiarray_umath as umath  # type: ignore[attr-defined]  # private: not in numpy's stubs
    except ImportError:  # numpy 1.x
        from numpy.core import _multiarray_umath as umath
    found = umath.__cpu_features__
    return {
        "baseline": list(umath.__cpu_baseline__),
        "dispatched": [feature for feature in umath.__cpu_dispatch__ if found.get(feature)],
    }


def kernel_identity() -> dict[str, Any]:
    """What identifies the kernels a stabilization runs on, as JSON data.

    Two runs with the same identity, seed and parameters make the same table bit for bit; with another
    identity they make a table of the same measures, not the same bits.

    Returns
    -------
    dict
        ``numpy`` and ``scipy``: their versions; ``numpy_simd``: the instruction sets numpy's build
        assumes (``baseline``) and those of this processor it dispatches to (``dispatched``); ``blas``:
        every BLAS library numpy and scipy load (and any other the process has loaded), each as its
        ``internal_api``, ``version`` and ``architecture`` (the core picked for this processor) from
        :func:`threadpoolctl.threadpool_info`, sorted and without repeats. No paths and no thread counts.
    """
    import numpy as np
    import scipy

    # threadpoolctl ships no type information
    from threadpoolctl import threadpool_info  # type: ignore[import-untyped, import-not-found, unused-ignore]

    load_optimizer_libraries()
    keys = ("internal_api", "version", "architecture")
    cores = {tuple(str(info.get(key)) for key in keys) for info in threadpool_info() if info["user_api"] == "blas"}
    return {
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numpy_simd": _numpy_simd(),
        "blas": [dict(zip(keys, core)) for core in sorted(cores)],
    }
