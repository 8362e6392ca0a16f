"""`python3 -m meshcoarsen batch ...`: the program's `meshcoarsen batch`."""

import sys

from ._batch import main

if len(sys.argv) < 2 or sys.argv[1] != "batch":
    sys.stderr.write("usage: python3 -m meshcoarsen batch IN... -o OUTDIR -n N|P% [options]\n")
    sys.exit(2)
sys.exit(main(sys.argv[2:]))
