"""pip route to the raycontact Python module, offline with Debian's python3, setuptools and
pybind11 (python3-pybind11, python3-numpy, python3-dev, libeigen3-dev):

    python3 -m venv --system-site-packages .venv
    .venv/bin/pip install --no-build-isolation ./python

(--no-build-isolation: pip would otherwise try to download setuptools and pybind11.) The CMake
route (`cmake --install build`) installs the same package.
"""
import os
import re

import sys

from setuptools import setup

_INTERPRETER = (
    "raycontact: building the module needs {what} in the interpreter that runs pip ({exe}). With "
    "Debian's packages: apt-get install python3-pybind11 python3-numpy python3-dev, then use "
    "Debian's interpreter: /usr/bin/python3 -m venv --system-site-packages .venv; "
    ".venv/bin/pip install --no-build-isolation ./python. With another python3 (pyenv, conda): "
    "pip install pybind11 numpy into it first.")
try:
    from pybind11.setup_helpers import ParallelCompile, Pybind11Extension, build_ext
except ImportError:
    raise SystemExit(_INTERPRETER.format(what="pybind11", exe=sys.executable))
try:
    import numpy  # noqa: F401  (the module's arrays are numpy arrays)
except ImportError:
    raise SystemExit(_INTERPRETER.format(what="numpy", exe=sys.executable))

here = os.path.dirname(os.path.abspath(__file__))
include = os.path.join(here, "..", "include")
include_opensim = os.path.join(here, "..", "opensim", "include")  # module opensim's own root
eigen = next((d for d in ("/usr/include/eigen3", "/usr/local/include/eigen3") if os.path.isdir(d)), None)
if not os.path.isdir(include) or eigen is None:
    raise SystemExit("raycontact: needs the repository's include/ beside python/ and Eigen 3 (apt-get install libeigen3-dev)")

# The one version string (include/raycontact/core/version.hpp).
with open(os.path.join(include, "raycontact", "core", "version.hpp")) as fh:
    version = re.search(r'#define RAYCONTACT_VERSION "([0-9.]+)"', fh.read()).group(1)

# The five sources compile in parallel (one job per core; RAYCONTACT_BUILD_JOBS=N to choose).
ParallelCompile("RAYCONTACT_BUILD_JOBS").install()

# joint_mechanics needs pugixml (libpugixml-dev); without it the module is built without it.
opensim = os.path.exists("/usr/include/pugixml.hpp")

setup(
    name="raycontact",
    version=version,
    description="Ray-cast collision detection and elastic-foundation cartilage contact (numpy in, numpy out)",
    license="MIT",
    packages=["raycontact"],
    package_data={"raycontact": ["_core.pyi", "py.typed"]},
    ext_modules=[Pybind11Extension("raycontact._core", ["src/module.cpp", "src/mesh.cpp", "src/contact.cpp", "src/tools.cpp", "src/opensim.cpp"],
                                   include_dirs=[include, include_opensim, eigen], cxx_std=17,
                                   define_macros=[("RAYCONTACT_PYTHON_OPENSIM", "1")] if opensim else [],
                                   libraries=["pugixml"] if opensim else [],
                                   extra_compile_args=["-O3"], extra_link_args=["-pthread"])],
    cmdclass={"build_ext": build_ext},
    install_requires=["numpy"],
    python_requires=">=3.8",
    zip_safe=False,
)
