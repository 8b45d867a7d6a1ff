"""setup.py - the Python module's build step (pyproject.toml has the rest):
`make lib` builds libreparam from this repository's C sources with the
flags of each instruction set's copy, and the shared library goes into the
package, where reparam/__init__.py loads it."""
import os
import re
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def version():
    with open(os.path.join(HERE, "Makefile")) as f:
        return re.search(r"^VERSION\s*=\s*(\S+)", f.read(), re.M).group(1)


class BuildWithLibrary(build_py):
    def run(self):
        subprocess.check_call(["make", "-s", "lib"], cwd=HERE)
        super().run()
        dst = os.path.join(self.build_lib, "reparam", "libreparam.so")
        shutil.copy(os.path.join(HERE, "build", "libreparam.so." + version()), dst)


class BinaryDistribution(Distribution):
    """The wheel holds a compiled library: tag it for this platform."""

    def has_ext_modules(self):
        return True


setup(version=version(), cmdclass={"build_py": BuildWithLibrary},
      distclass=BinaryDistribution)
