"""The compiled planner kernels (src/planner/_kernels.c); everything else is in pyproject.toml."""

import sys

import numpy
from setuptools import Extension, setup

# Keep a * b + c as two roundings (no fused multiply-add), as numpy computes it.
_FLAGS = [] if sys.platform == "win32" else ["-O2", "-ffp-contract=off"]

setup(
    ext_modules=[
        Extension(
            "planner._kernels",
            ["src/planner/_kernels.c"],
            # The kernels read numpy arrays' headers directly (numpy's C API).
            include_dirs=[numpy.get_include()],
            extra_compile_args=_FLAGS,
        )
    ]
)
