"""Install the evoreg Python package: `pip install ./python` from the
repository (see README.md). The build step compiles the library's sources,
../lib/*.cpp as lib/sources.mk lists them, with the Makefile's LIB_FLAGS
into evoreg/libevoreg.so inside the package, which finds it there at import.

Nothing but setuptools (Debian's python3-setuptools) is needed to build;
there is deliberately no pyproject.toml, so that pip builds without an
isolated environment, offline, with the system's setuptools. Environment:
CXX (default c++), CXXFLAGS (default -O2).
"""

import os
import re
import shlex
import subprocess
from concurrent.futures import ThreadPoolExecutor

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
HEADER = os.path.join(REPO, "include", "evoreg.h")
SOURCES_MK = os.path.join(REPO, "lib", "sources.mk")

# The Makefile's LIB_FLAGS (the library's rules, lib/README.md).
LIB_FLAGS = ["-std=c++20", "-fno-exceptions", "-fno-rtti", "-fno-threadsafe-statics",
             "-fno-math-errno", "-fvisibility=hidden", "-fPIC", "-ftree-vectorize"]


def need_repository():
    for path in (HEADER, SOURCES_MK):
        if not os.path.exists(path):
            raise SystemExit(f"evoreg: {path} not found: build the Python package from the "
                             "evoreg repository (pip install ./python), whose C sources it "
                             "compiles")


def version():
    need_repository()
    text = open(HEADER).read()
    return ".".join(re.search(rf"#define EVOREG_VERSION_{part} (\d+)", text).group(1)
                    for part in ("MAJOR", "MINOR", "PATCH"))


def library_sources():
    need_repository()
    names = re.findall(r"lib/[\w./-]+\.cpp", open(SOURCES_MK).read())
    if not names:
        raise SystemExit(f"evoreg: no sources listed in {SOURCES_MK}")
    return [os.path.join(REPO, n) for n in names]


def run(cmd):
    print(" ".join(shlex.quote(c) for c in cmd), flush=True)
    done = subprocess.run(cmd)
    if done.returncode != 0:
        raise SystemExit(f"evoreg: command failed ({done.returncode}): {' '.join(cmd)}")


def build_library(out, tmp_dir):
    """Compile lib/*.cpp (in parallel) and link them into `out`."""
    cxx = shlex.split(os.environ.get("CXX", "c++"))
    cxxflags = shlex.split(os.environ.get("CXXFLAGS", "-O2"))
    os.makedirs(tmp_dir, exist_ok=True)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    jobs = []
    for src in library_sources():
        obj = os.path.join(tmp_dir, os.path.basename(src)[:-len(".cpp")] + ".o")
        jobs.append((cxx + cxxflags + LIB_FLAGS + ["-c", src, "-o", obj], obj))
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        list(pool.map(run, [cmd for cmd, _ in jobs]))
    run(cxx + cxxflags + ["-shared", "-Wl,-soname,libevoreg.so.0"] + [o for _, o in jobs]
        + ["-lm", "-o", out])


class BuildPyWithLibrary(build_py):
    """build_py, then the shared library into the built package."""

    def run(self):
        super().run()
        build = self.get_finalized_command("build")
        build_library(os.path.join(self.build_lib, "evoreg", "libevoreg.so"),
                      os.path.join(build.build_temp, "evoreg-lib"))


class BinaryDistribution(Distribution):
    """The package carries a native library: not a pure-Python wheel."""

    def has_ext_modules(self):
        return True


cmdclass = {"build_py": BuildPyWithLibrary}
try:
    from wheel.bdist_wheel import bdist_wheel

    class BdistWheelAnyPython(bdist_wheel):
        """Tagged py3-none-<platform>: the library is loaded with ctypes, so
        the wheel does not depend on the Python version's ABI."""

        def get_tag(self):
            return ("py3", "none", super().get_tag()[2])

    cmdclass["bdist_wheel"] = BdistWheelAnyPython
except ImportError:
    pass


setup(
    name="evoreg",
    version=version(),
    description="Register a template image into a scene (translation and scale): "
                "a ctypes binding of the evoreg C library",
    long_description=open(os.path.join(HERE, "README.md")).read(),
    long_description_content_type="text/markdown",
    packages=["evoreg"],
    # PEP 561: the package's annotations are its type hints.
    package_data={"evoreg": ["py.typed"]},
    python_requires=">=3.8",
    install_requires=["numpy>=1.20"],   # numpy.typing
    distclass=BinaryDistribution,
    cmdclass=cmdclass,
    zip_safe=False,
)
