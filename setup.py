"""The build of the Python package with the library inside it (pyproject.toml
says what the package is). setuptools compiles the library's C sources, the
list of CMakeLists.txt (MCO_SOURCES), as CMake's Release build does (-O3,
no contraction of a * b + c, so the same bytes as the program), into a
shared object inside the package that the binding loads through cffi;
links the program (cli/main.c) from the same objects, as the package's
`meshcoarsen/_bin/meshcoarsen`, which `python -m meshcoarsen` runs; and
writes the package's _config.py (where the library and its header are,
relative to the package) and a copy of the header beside them. The version
is the header's MCO_VERSION_STRING."""

import glob
import os
import re
import shutil

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
FLAGS = ["-std=c11", "-O3", "-ffp-contract=off", "-fvisibility=hidden", "-pthread"]


def read(path):
    with open(os.path.join(HERE, path), encoding="utf-8") as f:
        return f.read()


def library_sources():
    block = re.search(r"set\(MCO_SOURCES\s+(.*?)\)", read("CMakeLists.txt"), re.S).group(1)
    return block.split()


def version():
    return re.search(r'#define MCO_VERSION_STRING "([^"]+)"', read("include/meshcoarsen.h")).group(1)


CONFIG = '''"""Where the library and its header are: inside the package (written by setup.py)."""
import os

_HERE = os.path.dirname(os.path.abspath(__file__))
LIBRARY = os.path.join(_HERE, %r)
HEADER = os.path.join(_HERE, "meshcoarsen.h")
PROGRAM = os.path.join(_HERE, "_bin", "meshcoarsen")
'''


class BuildLibrary(build_ext):
    """The library (an extension without Python's entry point: cffi opens it),
    then the program from the same objects."""

    def build_extension(self, ext):
        super().build_extension(ext)
        objects = self.compiler.object_filenames(ext.sources, output_dir=self.build_temp)
        main = self.compiler.compile(
            ["cli/main.c"], output_dir=self.build_temp, include_dirs=["include"],
            extra_postargs=FLAGS,
        )
        package = os.path.dirname(self.get_ext_fullpath(ext.name))
        self.compiler.link_executable(
            main + objects, "meshcoarsen", output_dir=os.path.join(package, "_bin"),
            libraries=["z", "m"], extra_postargs=["-pthread"],
        )


class BuildPackage(build_py):
    """The Python sources, the header and _config.py (which names the
    library's file as build_ext names it)."""

    def run(self):
        super().run()
        package = os.path.join(self.build_lib, "meshcoarsen")
        shutil.copyfile(os.path.join(HERE, "include", "meshcoarsen.h"),
                        os.path.join(package, "meshcoarsen.h"))
        name = os.path.basename(self.get_finalized_command("build_ext").get_ext_filename(
            "meshcoarsen._libmeshcoarsen"))
        with open(os.path.join(package, "_config.py"), "w", encoding="utf-8") as f:
            f.write(CONFIG % name)


setup(
    version=version(),
    ext_modules=[Extension(
        "meshcoarsen._libmeshcoarsen", sources=library_sources(), include_dirs=["include", "src"],
        depends=glob.glob("include/*.h") + glob.glob("src/*/*.h"),
        define_macros=[("NDEBUG", None)], extra_compile_args=FLAGS, libraries=["z", "m"],
        extra_link_args=["-pthread"],
    )],
    cmdclass={"build_ext": BuildLibrary, "build_py": BuildPackage},
    options={"build": {"build_base": "build-python"}},  # build/ is CMake's
)
