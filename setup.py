"""Builds hexnet's optional C kernel, src/hexnet/_kinematics.c, and puts the shipped specs into the wheel;
the rest of the package is pyproject.toml's.

The kernel repeats the kinematic world's inverse kinematics and posture fit bit for bit (see the file's
header). ``optional``: without a C compiler hexnet installs without it and runs the Python definitions.
``-ffp-contract=off`` keeps the compiler from fusing a multiply and an add into one rounding.

The specs under spec/ are copied to hexnet/specs/ in the built package, so that ``hexnet reproduce``
works from a wheel (hexnet.shipped); a checkout reads spec/ itself, so there is one copy in the repository.
"""

import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


class BuildWithSpecs(build_py):
    def run(self):
        super().run()
        if self.editable_mode:
            return  # an editable install reads spec/ in place
        target = Path(self.build_lib) / "hexnet" / "specs"
        target.mkdir(parents=True, exist_ok=True)
        for name in ("hexapod.yaml", "dante2.yaml"):
            shutil.copyfile(HERE / "spec" / name, target / name)


setup(cmdclass={"build_py": BuildWithSpecs},
      ext_modules=[Extension("hexnet._kinematics", ["src/hexnet/_kinematics.c"], optional=True,
                             extra_compile_args=["-ffp-contract=off", "-fno-fast-math"])])
