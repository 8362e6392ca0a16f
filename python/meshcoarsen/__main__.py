"""`python3 -m meshcoarsen ...` (and the `meshcoarsen` command that pip
installs): the program's command line. `batch` runs here, each file in a
process of the program; every other command is the program's own, run in
place of this process: the program inside the package where pip built it
(setup.py), else the one on PATH (scripts/setup.sh installs it)."""

import os
import shutil
import sys

from . import _config


def _program():
    bundled = getattr(_config, "PROGRAM", None)
    if bundled and os.access(bundled, os.X_OK):
        return bundled
    this = os.path.realpath(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    for folder in os.environ.get("PATH", "").split(os.pathsep):
        found = shutil.which("meshcoarsen", path=folder or ".")
        if found and os.path.realpath(found) != this:  # not this command again
            return found
    return None


def run():
    args = sys.argv[1:]
    program = _program()
    if args and args[0] == "batch":
        if program and not os.environ.get("MESHCOARSEN_PROGRAM"):
            os.environ["MESHCOARSEN_PROGRAM"] = program
        from ._batch import main

        return main(args[1:])
    if not program:
        sys.stderr.write("meshcoarsen: the program is neither in the package nor on PATH\n")
        return 2
    sys.stdout.flush()
    os.execv(program, [program] + args)
    return 2  # not reached


if __name__ == "__main__":
    sys.exit(run())
