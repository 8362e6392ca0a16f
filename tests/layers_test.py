#!/usr/bin/env python3
"""The layout's rules, checked on the sources (README, Source layout): no
source file directly in src/; every include between src/'s folders runs
one way (common below everything; io and mesh on common; coarsen and
measure on mesh; report on all of them), a folder's private headers
(coarsen/stages.h, coarsen/moves.h) are included only from its own files;
the program includes only the public header; each folder's headers under
400 lines and every source file under 1,000."""
import os, re, sys

from checks import check, finish

root = sys.argv[1]
src = os.path.join(root, "src")
below = {"common": set(), "io": {"common"}, "mesh": {"common"}, "coarsen": {"common", "mesh"},
         "measure": {"common", "mesh"}, "report": {"common", "io", "mesh", "coarsen", "measure"}}
public = {f"{d}/{d}.h" for d in below}
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

loose = [f for f in os.listdir(src) if os.path.isfile(os.path.join(src, f))]
check("no source file directly in src/", not loose, " ".join(loose))
check("the folders of src/ are the layers", set(os.listdir(src)) == set(below),
      " ".join(sorted(os.listdir(src))))
wrong, private, long_files = [], [], []
for folder in sorted(below):
    for name in sorted(os.listdir(os.path.join(src, folder))):
        path = os.path.join(src, folder, name)
        text = open(path, encoding="utf-8").read()
        lines = text.count("\n")
        if name.endswith(".h") and lines > 400 or name.endswith(".c") and lines > 1000:
            long_files.append(f"{folder}/{name} ({lines} lines)")
        for inc in include.findall(text):
            if inc == "meshcoarsen.h":
                continue
            other = inc.split("/")[0]
            if other != folder and other not in below[folder]:
                wrong.append(f"{folder}/{name} includes {inc}")
            elif other != folder and inc not in public:
                private.append(f"{folder}/{name} includes {inc}, private to {other}/")
check("every include between folders runs one way", not wrong, "; ".join(wrong))
check("a folder's private headers stay in the folder", not private, "; ".join(private))
check("headers under 400 lines, sources under 1,000", not long_files, "; ".join(long_files))
cli = [inc for f in os.listdir(os.path.join(root, "cli")) if f.endswith(".c")
       for inc in include.findall(open(os.path.join(root, "cli", f), encoding="utf-8").read())]
check("the program includes only the public header", cli == ["meshcoarsen.h"], " ".join(cli))
finish()
