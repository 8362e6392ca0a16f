#!/usr/bin/env python3
"""Writes the seed corpus of the reader fuzzers into fuzz/corpus/<fmt>/:
small valid and almost-valid PLY (ascii, binary little and big endian, faces
and tristrips, extra properties and elements, several coordinate and index
types), OBJ, OFF and STL files, and gzip-compressed PLY files. Seeds are
named seed-*; files named regression-* (inputs that once failed) are left
alone. Standard library only; the output is deterministic.

usage: make_seeds.py [CORPUS_DIR]   (default: corpus/ beside this script)
"""
import gzip
import os
import struct
import sys

TETRA_V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
# a unit cube as quads
CUBE_V = [(x, y, z) for z in (0.0, 1.0) for y in (0.0, 1.0) for x in (0.0, 1.0)]
CUBE_Q = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
# a 3x2 grid as one triangle strip, and two strips separated by -1
STRIP_V = [(float(i % 3), float(i // 3), 0.0) for i in range(6)]
STRIP = [0, 3, 1, 4, 2, 5]
STRIPS = [0, 3, 1, 4, -1, 1, 4, 2, 5]

ENDIAN = {"binary_little_endian": "<", "binary_big_endian": ">"}
TYPECODE = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i", "uint": "I",
            "float": "f", "double": "d", "int8": "b", "uint8": "B", "int16": "h",
            "uint16": "H", "int32": "i", "uint32": "I", "float32": "f", "float64": "d"}


def fmt_num(v):
    return repr(float(v)) if isinstance(v, float) else str(v)


def ply(encoding, elements, comments=(), eol="\n", final_eol=True):
    """elements: list of (name, properties, records); a property is
    (type, name) or ('list', count_type, item_type, name); a record is a
    tuple with one value per property (a list for list properties)."""
    head = ["ply", f"format {encoding} 1.0"] + [f"comment {c}" for c in comments]
    for name, props, records in elements:
        head.append(f"element {name} {len(records)}")
        for p in props:
            head.append("property " + " ".join(p))
    head.append("end_header")
    out = eol.join(head).encode() + eol.encode()
    if encoding == "ascii":
        lines = []
        for _, props, records in elements:
            for rec in records:
                words = []
                for p, v in zip(props, rec):
                    if p[0] == "list":
                        words.append(str(len(v)))
                        words += [fmt_num(x) for x in v]
                    else:
                        words.append(fmt_num(v))
                lines.append(" ".join(words))
        body = eol.join(lines)
        if final_eol:
            body += eol
        return out + body.encode()
    e = ENDIAN[encoding]
    for _, props, records in elements:
        for rec in records:
            for p, v in zip(props, rec):
                if p[0] == "list":
                    out += struct.pack(e + TYPECODE[p[1]], len(v))
                    out += struct.pack(e + TYPECODE[p[2]] * len(v), *v)
                else:
                    out += struct.pack(e + TYPECODE[p[0]], v)
    return out


def xyz(t):
    return [(t, "x"), (t, "y"), (t, "z")]


def faces(count_type, index_type):
    return [("list", count_type, index_type, "vertex_indices")]


def ply_seeds():
    s = {}
    V, F = [tuple(v) for v in TETRA_V], [[*f] for f in TETRA_F]
    s["ascii-tetra.ply"] = ply("ascii", [("vertex", xyz("float"), V),
                                         ("face", faces("uchar", "int"), [(f,) for f in F])])
    s["ascii-cube-quads-extra.ply"] = ply(
        "ascii",
        [("vertex", xyz("float") + [("float", "nx"), ("uchar", "red"), ("uchar", "green")],
          [v + (0.5, 255, 7) for v in CUBE_V]),
         ("face", faces("uchar", "uint") + [("uchar", "flags")], [(list(q), 1) for q in CUBE_Q]),
         ("edge", [("int", "vertex1"), ("int", "vertex2")], [(0, 1), (1, 3)])],
        comments=["made by make_seeds.py", "a cube"])
    s["ascii-tristrips.ply"] = ply("ascii", [("vertex", xyz("float"), STRIP_V),
                                             ("tristrips", faces("int", "int"), [(STRIPS,)])])
    s["ascii-crlf-double.ply"] = ply("ascii", [("vertex", xyz("double"), V),
                                               ("face", faces("uchar", "int"), [(f,) for f in F])],
                                     eol="\r\n")
    s["ascii-no-final-newline.ply"] = ply("ascii", [("vertex", xyz("float"), V),
                                                    ("face", faces("uchar", "int"),
                                                     [(f,) for f in F])], final_eol=False)
    s["ascii-int-coords-vertex-index.ply"] = ply(
        "ascii", [("vertex", xyz("int"), [(0, 0, 0), (1, 0, 0), (0, 1, 0)]),
                  ("face", [("list", "uchar", "int", "vertex_index")], [([0, 1, 2],)])])
    s["ascii-face-before-vertex.ply"] = ply("ascii", [("face", faces("uchar", "int"), [(f,) for f in F]),
                                                      ("vertex", xyz("float"), V)])
    s["ascii-exponents.ply"] = ply("ascii", [("vertex", xyz("double"),
                                              [(1e-300, -2.5e10, 3.0), (1.5e300, 0.1, -0.0),
                                               (7.0, 8.0, 9.0)]),
                                             ("face", faces("uchar", "int"), [([0, 1, 2],)])])
    s["binle-float-int.ply"] = ply("binary_little_endian",
                                   [("vertex", xyz("float"), V),
                                    ("face", faces("uchar", "int"), [(f,) for f in F])])
    s["binle-quads-int.ply"] = ply("binary_little_endian",
                                   [("vertex", xyz("float"), CUBE_V),
                                    ("face", faces("uchar", "int"), [(list(q),) for q in CUBE_Q])])
    s["binbe-double-uint.ply"] = ply("binary_big_endian",
                                     [("vertex", xyz("double"), V),
                                      ("face", faces("uchar", "uint"), [(f,) for f in F])])
    s["binbe-float-int.ply"] = ply("binary_big_endian",
                                   [("vertex", xyz("float"), V),
                                    ("face", faces("uchar", "int"), [(f,) for f in F])])
    s["binle-uchar-index.ply"] = ply("binary_little_endian",
                                     [("vertex", xyz("float"), V),
                                      ("face", faces("uchar", "uchar"), [(f,) for f in F])])
    s["binle-ushort-index-ushort-count.ply"] = ply(
        "binary_little_endian",
        [("vertex", xyz("float32"), CUBE_V),
         ("face", faces("ushort", "ushort"), [(list(q),) for q in CUBE_Q])])
    s["binbe-short-coords-int16.ply"] = ply(
        "binary_big_endian",
        [("vertex", [("short", "x"), ("short", "y"), ("short", "z")], [(0, 0, 0), (1, 0, 0), (0, 1, 0)]),
         ("face", faces("char", "int16"), [([0, 1, 2],)])])
    s["binle-extra-props.ply"] = ply(
        "binary_little_endian",
        [("vertex", [("uchar", "red")] + xyz("double") + [("list", "uchar", "float", "texcoord")],
          [(9,) + v + ([0.25, 0.5],) for v in V]),
         ("face", [("int", "material")] + faces("uint8", "uint32") + [("float", "quality")],
          [(3, f, 0.5) for f in F]),
         ("material", [("float", "shininess")], [(1.0,), (2.0,)])],
        comments=["extra properties in every element"])
    s["binle-tristrips-int.ply"] = ply("binary_little_endian",
                                       [("vertex", xyz("float"), STRIP_V),
                                        ("tristrips", faces("int", "int"), [(STRIPS,)])])
    s["binbe-tristrips-uint.ply"] = ply("binary_big_endian",
                                        [("vertex", xyz("float"), STRIP_V),
                                         ("tristrips", faces("uint", "uint"),
                                          [([v & 0xffffffff for v in STRIPS],)])])
    s["binle-tristrip-single.ply"] = ply("binary_little_endian",
                                         [("vertex", xyz("float"), STRIP_V),
                                          ("tristrips", faces("uchar", "ushort"), [(STRIP,)])])
    s["binle-empty-elements.ply"] = ply("binary_little_endian",
                                        [("vertex", xyz("float"), []),
                                         ("face", faces("uchar", "int"), [])])
    # almost valid: an index out of range, a NaN, a truncated body
    s["almost-index-out-of-range.ply"] = ply("ascii", [("vertex", xyz("float"), V),
                                                       ("face", faces("uchar", "int"), [([0, 1, 4],)])])
    s["almost-nan.ply"] = ply("binary_little_endian",
                              [("vertex", xyz("float"), [V[0], V[1], (float("nan"), 0.0, 0.0)]),
                               ("face", faces("uchar", "int"), [([0, 1, 2],)])])
    s["almost-truncated.ply"] = ply("binary_little_endian",
                                    [("vertex", xyz("float"), V),
                                     ("face", faces("uchar", "int"), [(f,) for f in F])])[:-5]
    return s


def obj_seeds():
    s = {}
    s["tetra.obj"] = "".join(f"v {x} {y} {z}\n" for x, y, z in TETRA_V) + \
        "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in TETRA_F)
    s["corners.obj"] = (
        "# corners of every kind\nmtllib a.mtl\no thing\ng group\ns 1\nusemtl red\n"
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 1 0 0\n"
        "f 1/1 3/3 2/2\nf 1//1 2//1 4//1\nf 1/1/1 4/2/2 3/3/1\nf 2 3 4\nl 1 2\n")
    s["negative.obj"] = ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                         "v 0 0 1\nf -4/-1 -1/-1 -3/-1\nf -4//-1 -3//-1 -1//-1\n")
    s["polygons.obj"] = "".join(f"v {x} {y} {z}\n" for x, y, z in CUBE_V) + \
        "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in CUBE_Q) + \
        "v 2 0 0\nv 3 0 0\nv 3 1 0\nv 2.5 1.5 0\nv 2 1 0\nf 9 10 11 12 13\n"
    s["crlf-w-colour.obj"] = ("v 0 0 0 1.0\r\nv 1.5e0 0 0 1 0.5 0.5 0.5\r\nv 0 -1.25E-3 0\r\n"
                              "\tf 1 2 3 # comment\r\n")
    s["forward-refs.obj"] = "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
    s["no-final-newline.obj"] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3"
    s["almost-index-zero.obj"] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"
    s["almost-too-far.obj"] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"
    s["almost-inf.obj"] = "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"
    return {k: v.encode() for k, v in s.items()}


def off_seeds():
    s = {}
    body = "".join(f"{x} {y} {z}\n" for x, y, z in TETRA_V) + \
        "".join(f"3 {a} {b} {c}\n" for a, b, c in TETRA_F)
    s["tetra.off"] = "OFF\n4 4 6\n" + body
    s["comments.off"] = "# leading comment\n\nOFF # keyword\n# counts next\n4 4 0\n\n" + \
        "".join(f"{x} {y} {z} # v\n" for x, y, z in TETRA_V) + "# faces\n" + \
        "".join(f"3 {a} {b} {c}\n" for a, b, c in TETRA_F)
    s["counts-on-keyword-line.off"] = "OFF 4 4 6\n" + body
    s["coff.off"] = "COFF\n4 4 6\n" + "".join(f"{x} {y} {z} 255 0 0 255\n" for x, y, z in TETRA_V) + \
        "".join(f"3 {a} {b} {c} 0.5 0.5 0.5\n" for a, b, c in TETRA_F)
    s["noff.off"] = "NOFF\n4 4 6\n" + "".join(f"{x} {y} {z} 0 0 1\n" for x, y, z in TETRA_V) + \
        "".join(f"3 {a} {b} {c}\n" for a, b, c in TETRA_F)
    s["stcnoff.off"] = "STCNOFF\n3 1 3\n0 0 0 0 0 1 1 0 0 1 0 0\n1 0 0 0 0 1 1 0 0 1 1 0\n" \
        "0 1 0 0 0 1 1 0 0 1 0 1\n3 0 1 2\n"
    s["4off.off"] = "4OFF\n3 1 3\n0 0 0 1\n2 0 0 2\n0 0.5 0 0.5\n3 0 1 2\n"
    s["noff-dim.off"] = "nOFF\n3\n3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    s["quads.off"] = "OFF\n8 6 12\n" + "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V) + \
        "".join("4 " + " ".join(map(str, q)) + "\n" for q in CUBE_Q)
    s["crlf.off"] = ("OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n")
    s["no-final-newline.off"] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"
    s["almost-count-too-big.off"] = "OFF\n4 5 0\n" + body
    s["almost-index-out-of-range.off"] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"
    return {k: v.encode() for k, v in s.items()}


def stl_binary(tris, header=b"binary stl from make_seeds.py", count=None):
    out = header.ljust(80, b"\0")[:80]
    out += struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        out += struct.pack("<3f", 0.0, 0.0, 1.0)
        for v in t:
            out += struct.pack("<3f", *v)
        out += b"\0\0"
    return out


def stl_seeds():
    s = {}
    tris = [[TETRA_V[i] for i in f] for f in TETRA_F]

    def facet(vs, eol="\n"):
        return (f"  facet normal 0 0 1{eol}    outer loop{eol}" +
                "".join(f"      vertex {x} {y} {z}{eol}" for x, y, z in vs) +
                f"    endloop{eol}  endfacet{eol}")
    s["ascii-tetra.stl"] = ("solid tetra\n" + "".join(facet(t) for t in tris) + "endsolid tetra\n").encode()
    s["ascii-two-solids-quad.stl"] = (
        "solid a\n" + facet(tris[0]) + "endsolid a\nsolid b\n" +
        facet([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]) + "endsolid b\n").encode()
    s["ascii-crlf-exponent.stl"] = ("solid x\r\n" + facet([(0, 0, 0), (1e0, 0, 0), (0, 1.5E-2, -0.0)], "\r\n") +
                                    "endsolid x\r\n").encode()
    s["ascii-empty-solid.stl"] = b"solid nothing\nendsolid nothing\n"
    s["binary-tetra.stl"] = stl_binary(tris)
    s["binary-solid-header.stl"] = stl_binary(tris, header=b"solid looks like ascii")
    s["binary-zero.stl"] = stl_binary([])
    s["almost-binary-count-wrong.stl"] = stl_binary(tris, count=5)
    s["almost-ascii-no-endsolid.stl"] = ("solid tetra\n" + facet(tris[0])).encode()
    return s


def gz(data, **kw):
    return gzip.compress(data, compresslevel=9, mtime=0)


def gz_seeds(plys):
    s = {}
    for name in ("ascii-tetra.ply", "binle-float-int.ply", "binbe-double-uint.ply",
                 "ascii-tristrips.ply", "binle-extra-props.ply"):
        s[name + ".gz"] = gz(plys[name])
    data = plys["ascii-cube-quads-extra.ply"]
    s["two-members.ply.gz"] = gz(data[:100]) + gz(data[100:])
    s["zero-padding.ply.gz"] = gz(plys["binle-quads-int.ply"]) + b"\0" * 16
    s["trailing-garbage.ply.gz"] = gz(plys["ascii-tetra.ply"]) + b"garbage"
    s["almost-truncated.ply.gz"] = gz(plys["binle-quads-int.ply"])[:-6]
    s["almost-bad-crc.ply.gz"] = gz(plys["ascii-tetra.ply"])[:-8] + b"\0\0\0\0" + \
        gz(plys["ascii-tetra.ply"])[-4:]
    return s


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "corpus")
    plys = ply_seeds()
    sets = {"ply": plys, "obj": obj_seeds(), "off": off_seeds(), "stl": stl_seeds(),
            "gz": gz_seeds(plys)}
    total = 0
    for fmt, files in sets.items():
        d = os.path.join(root, fmt)
        os.makedirs(d, exist_ok=True)
        for name in os.listdir(d):  # replace old seeds, keep regressions and merged inputs
            if name.startswith("seed-"):
                os.remove(os.path.join(d, name))
        files["empty"] = b""
        for name, data in sorted(files.items()):
            assert len(data) < 4096, name
            with open(os.path.join(d, "seed-" + name), "wb") as f:
                f.write(data)
            total += len(data)
    print(f"wrote {sum(len(f) for f in sets.values())} seeds, {total} bytes, under {root}")


if __name__ == "__main__":
    main()
