"""Build of the compiled noise kernels; everything else about the package is in pyproject.toml."""

import sys

from setuptools import Extension, setup

# optional: without a C compiler the install still succeeds and TableNoise uses the plain-numpy
# reference kernels (correct, only slower); the test suite reports a missing extension.
kernels = Extension(
    "stabnoise.noise._ckernels",
    sources=["src/stabnoise/noise/_ckernels.c"],
    depends=["src/stabnoise/noise/_ckernels_real.h", "src/stabnoise/noise/_kernels_common.h"],
    extra_compile_args=[] if sys.platform == "win32" else ["-O3"],
    optional=True,
)

# cellular noise's kernel: a module of its own, optional in the same way (numpy reference otherwise)
cellular = Extension(
    "stabnoise.noise._ccellular",
    sources=["src/stabnoise/noise/_ccellular.c"],
    depends=["src/stabnoise/noise/_kernels_common.h"],
    extra_compile_args=[] if sys.platform == "win32" else ["-O3"],
    optional=True,
)

setup(ext_modules=[kernels, cellular])
