"""Builds hexnet's optional C kernel, src/hexnet/_kinematics.c; the rest of the package is pyproject.toml's.

The kernel repeats the kinematic world's inverse kinematics and posture fit bit for bit (see the file's
header). ``optional``: without a C compiler hexnet installs without it and runs the Python definitions.
``-ffp-contract=off`` keeps the compiler from fusing a multiply and an add into one rounding.
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("hexnet._kinematics", ["src/hexnet/_kinematics.c"], optional=True,
                             extra_compile_args=["-ffp-contract=off", "-fno-fast-math"])])
