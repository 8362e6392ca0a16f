"""Puts the meshcoarsen Python package into a folder with the paths of the
library and header it is to load (its _config.py).

    python3 python/stage.py DEST --pkg-config        (the installed library,
                                                     found by pkg-config)
    python3 python/stage.py DEST LIBRARY HEADER      (e.g. a build tree's)

DEST/meshcoarsen/ is replaced by the package. Debian's python3 imports it
from any directory when DEST is /usr/local/lib/python3.X/dist-packages."""

import os
import shutil
import subprocess
import sys


def pkg_config(variable):
    out = subprocess.run(
        ["pkg-config", "--variable=" + variable, "meshcoarsen"], capture_output=True, text=True
    )
    if out.returncode != 0 or not out.stdout.strip():
        sys.exit("stage.py: pkg-config finds no meshcoarsen (%s)" % out.stderr.strip())
    return os.path.realpath(out.stdout.strip())


def main(argv):
    if len(argv) == 3 and argv[2] == "--pkg-config":
        libdir, includedir = pkg_config("libdir"), pkg_config("includedir")
        version = subprocess.run(
            ["pkg-config", "--modversion", "meshcoarsen"], capture_output=True, text=True, check=True
        ).stdout.strip()
        library = os.path.join(libdir, "libmeshcoarsen.so." + version.split(".")[0])
        header = os.path.join(includedir, "meshcoarsen.h")
    elif len(argv) == 4:
        library, header = os.path.realpath(argv[2]), os.path.realpath(argv[3])
    else:
        sys.exit(__doc__)
    for path in (library, header):
        if not os.path.isfile(path):
            sys.exit("stage.py: %s does not exist" % path)
    source = os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshcoarsen")
    dest = os.path.join(argv[1], "meshcoarsen")
    if os.path.isdir(dest):
        shutil.rmtree(dest)
    os.makedirs(dest)
    for name in sorted(os.listdir(source)):
        if name.endswith(".py") and name != "_config.py":
            shutil.copyfile(os.path.join(source, name), os.path.join(dest, name))
    with open(os.path.join(dest, "_config.py"), "w", encoding="utf-8") as f:
        f.write('"""Where the library and its header are (written by stage.py)."""\n')
        f.write("LIBRARY = %r\nHEADER = %r\n" % (library, header))
    print("meshcoarsen Python package in %s (library %s)" % (dest, library))


if __name__ == "__main__":
    main(sys.argv)
