#!/usr/bin/env python3
"""Makes the bad-input corpus: broken files for every reader, each with the
kind of location its error message must give. Standard library only; the
files are made at test time (check_bad_inputs.py calls cases() and write()),
so no binary is committed. Run alone, it writes the corpus into a folder:

    make_bad_inputs.py OUT_DIR

Each case is (name, data, where): `where` is "line" (the message must give
"NAME:LINE:"), "byte" ("NAME: byte N:"), a tuple ("line", N) or ("byte", N)
for an exact position, or None when no position is meaningful (empty files,
unknown extensions). data None means "made by the checker" (a directory).
"""
import gzip
import os
import random
import struct
import sys

V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def ply_header(encoding, nv=4, nf=4, vtype="float", count="uchar", index="int", face="face",
               extra=""):
    return (f"ply\nformat {encoding} 1.0\nelement vertex {nv}\nproperty {vtype} x\n"
            f"property {vtype} y\nproperty {vtype} z\n{extra}element {face} {nf}\n"
            f"property list {count} {index} vertex_indices\nend_header\n").encode()


def ply_ascii(nv=4, nf=4, verts=None, faces=None, wide=False, **kw):
    verts = V if verts is None else verts
    faces = F if faces is None else faces
    fmt = "{:.6f}" if wide else "{:g}"
    body = "".join(" ".join(fmt.format(c) if isinstance(c, float) else str(c) for c in v) + "\n"
                   for v in verts)
    body += "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)
    return ply_header("ascii", nv, nf, **kw) + body.encode()


def ply_binary(endian="<", nv=4, nf=4, verts=None, faces=None, vtype="float", index="int",
               count="uchar"):
    verts = V if verts is None else verts
    faces = F if faces is None else faces
    codes = {"float": "f", "double": "d", "int": "i", "uint": "I", "uchar": "B", "ushort": "H",
             "short": "h", "char": "b"}
    enc = "binary_little_endian" if endian == "<" else "binary_big_endian"
    out = ply_header(enc, nv, nf, vtype=vtype, count=count, index=index)
    for v in verts:
        out += v if isinstance(v, bytes) else struct.pack(endian + codes[vtype] * 3, *v)
    for f in faces:
        out += struct.pack(endian + codes[count], len(f)) + struct.pack(
            endian + codes[index] * len(f), *f)
    return out


def obj(verts=None, faces=None):
    verts = V if verts is None else verts
    faces = [tuple(i + 1 for i in f) for f in F] if faces is None else faces
    return ("".join("v " + " ".join(f"{c:g}" if isinstance(c, float) else str(c) for c in v) + "\n"
                    for v in verts) +
            "".join("f " + " ".join(str(i) for i in f) + "\n" for f in faces)).encode()


def off(nv=4, nf=4, verts=None, faces=None, keyword="OFF", wide=False):
    verts = V if verts is None else verts
    faces = F if faces is None else faces
    fmt = "{:.6f}" if wide else "{:g}"
    return (f"{keyword}\n{nv} {nf} 0\n" +
            "".join(" ".join(fmt.format(c) if isinstance(c, float) else str(c) for c in v) + "\n"
                    for v in verts) +
            "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)).encode()


def stl_ascii(tris=None, coords=None):
    tris = [[V[i] for i in f] for f in F] if tris is None else tris
    out = "solid tetra\n"
    for t in tris:
        out += "  facet normal 0 0 1\n    outer loop\n"
        for v in t:
            out += "      vertex " + " ".join(c if isinstance(c, str) else f"{c:g}" for c in v) + "\n"
        out += "    endloop\n  endfacet\n"
    return (out + "endsolid tetra\n").encode()


def stl_binary(tris=None, count=None, header=b"binary STL", raw=None):
    tris = [[V[i] for i in f] for f in F] if tris is None else tris
    out = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        out += struct.pack("<3f", 0, 0, 1)
        out += raw if raw is not None else b"".join(struct.pack("<3f", *v) for v in t)
        out += b"\0\0"
    return out


def garbage(seed, size):
    rng = random.Random(seed)
    return bytes(rng.randrange(256) for _ in range(size))


def gz(data):
    return gzip.compress(data, mtime=0)


F32_NAN = struct.pack("<I", 0x7fc00000)
F32_INF = struct.pack("<I", 0x7f800000)


def cases():
    c = []

    def add(name, data, where):
        c.append((name, data, where))

    # ---- PLY ----
    a = ply_ascii()
    aw = ply_ascii(wide=True)  # wide numbers: the size checks pass, parsing meets the cut
    add("ply-empty.ply", b"", None)
    add("ply-trunc-header-line1.ply", a[:2], ("line", 1))
    add("ply-trunc-header-middle.ply", a[:a.index(b"property float y")], ("line", 5))
    add("ply-trunc-header-end.ply", a[:a.index(b"end_header") + 7], ("line", 9))
    add("ply-ascii-trunc-after-header.ply", a[:a.index(b"end_header") + 11], ("line", 10))
    add("ply-ascii-trunc-vertex.ply", aw[:aw.index(b"end_header") + 11 + 40], ("line", 11))
    add("ply-ascii-trunc-face.ply", a[:-3], ("line", 17))
    for enc, e in (("le", "<"), ("be", ">")):
        b = ply_binary(e)
        h = b.index(b"end_header") + 11
        add(f"ply-bin{enc}-trunc-header.ply", b[:h - 4], ("line", 9))
        add(f"ply-bin{enc}-trunc-after-header.ply", b[:h], ("byte", h))
        add(f"ply-bin{enc}-trunc-vertex.ply", b[:h + 30], ("byte", h))
        add(f"ply-bin{enc}-trunc-face-count.ply", b[:h + 48 + 13], "byte")
        add(f"ply-bin{enc}-trunc-face-index.ply", b[:-2], "byte")
        add(f"ply-bin{enc}-vertices-more.ply", ply_binary(e, nv=5), "byte")
        add(f"ply-bin{enc}-vertices-fewer.ply", ply_binary(e, nv=3), "byte")
        add(f"ply-bin{enc}-faces-more.ply", ply_binary(e, nf=5), "byte")
        add(f"ply-bin{enc}-faces-fewer.ply", ply_binary(e, nf=3), "byte")
        add(f"ply-bin{enc}-index-out-of-range.ply", ply_binary(e, faces=F[:3] + [(1, 2, 4)]), "byte")
        add(f"ply-bin{enc}-index-negative.ply", ply_binary(e, faces=[(0, -1, 2)] + F[1:]), "byte")
        add(f"ply-bin{enc}-index-uint-max.ply",
            ply_binary(e, faces=[(0, 0xffffffff, 2)] + F[1:], index="uint"), "byte")
        add(f"ply-bin{enc}-list-count-255.ply", ply_binary(e, faces=F[:3] + [tuple(range(4)) * 1],
                                                           count="uchar")[:-16] +
            struct.pack(e + "B", 255) + b"\0" * 12, "byte")
        nan = F32_NAN if e == "<" else F32_NAN[::-1]
        inf = F32_INF if e == "<" else F32_INF[::-1]
        add(f"ply-bin{enc}-nan.ply", ply_binary(e, verts=V[:2] + [b"\0" * 4 + nan + b"\0" * 4] + V[3:]),
            "byte")
        add(f"ply-bin{enc}-inf.ply", ply_binary(e, verts=V[:3] + [inf + b"\0" * 8]), "byte")
    add("ply-binle-double-nan.ply",
        ply_binary(verts=V[:1] + [struct.pack("<3d", 0, float("nan"), 0)] + V[2:], vtype="double"),
        "byte")
    add("ply-binle-double-neg-inf.ply",
        ply_binary(verts=V[:3] + [struct.pack("<3d", 0, 0, float("-inf"))], vtype="double"), "byte")
    add("ply-binle-ushort-index-out-of-range.ply",
        ply_binary(faces=[(0, 65535, 2)] + F[1:], index="ushort"), "byte")
    add("ply-binle-uchar-index-out-of-range.ply",
        ply_binary(faces=[(0, 200, 2)] + F[1:], index="uchar"), "byte")
    add("ply-binle-face-two-vertices.ply", ply_binary(faces=[(0, 1)] + F[1:]), "byte")
    add("ply-binle-garbage-body.ply", ply_header("binary_little_endian") + garbage(7, 200), "byte")
    add("ply-ascii-vertices-more.ply", ply_ascii(nv=5), "line")
    add("ply-ascii-vertices-fewer.ply", ply_ascii(nv=3), "line")
    add("ply-ascii-faces-more.ply", ply_ascii(nf=5), "line")
    add("ply-ascii-faces-fewer.ply", ply_ascii(nf=3), ("line", 17))
    add("ply-ascii-index-out-of-range.ply", ply_ascii(faces=F[:3] + [(1, 2, 4)]), ("line", 17))
    add("ply-ascii-index-negative.ply", ply_ascii(faces=[(0, -1, 2)] + F[1:]), ("line", 14))
    add("ply-ascii-face-two-vertices.ply", ply_ascii(faces=F[:1] + [(0, 1)] + F[2:]), ("line", 15))
    for i, word in enumerate(("nan", "inf", "-inf", "infinity", "NaN", "1e999", "-1e400")):
        verts = V[:1] + [(0.0, word, 0.0)] + V[2:]
        add(f"ply-ascii-nonfinite-{i}.ply", ply_ascii(verts=verts), ("line", 11))
        add(f"ply-ascii-double-nonfinite-{i}.ply", ply_ascii(verts=verts, vtype="double"),
            ("line", 11))
    add("ply-ascii-word-in-number.ply", ply_ascii(verts=V[:3] + [(0.0, "zero", 0.0)]), ("line", 13))
    add("ply-ascii-float-index.ply", ply_ascii(faces=[("0.5", 1, 2)] + F[1:]), ("line", 14))
    add("ply-vertex-count-2^32-1.ply", ply_header("ascii", nv=4294967295, nf=0), ("line", 3))
    add("ply-vertex-count-2^32-2.ply", ply_header("ascii", nv=4294967294, nf=0) + b"0 0 0\n",
        "line")
    add("ply-vertex-count-2^64.ply", ply_header("ascii", nv=18446744073709551616, nf=0), ("line", 3))
    add("ply-face-count-2^32-1.ply", ply_ascii(nf=4294967295), "line")
    add("ply-binle-face-count-2^32-1.ply", ply_binary(nf=4294967295), "byte")
    add("ply-binle-vertex-count-2^32-2.ply", ply_binary(nv=4294967294), "byte")
    add("ply-vertex-count-negative.ply", ply_ascii(nv=-4), ("line", 3))
    add("ply-vertex-count-not-a-number.ply", ply_ascii(nv="4x"), ("line", 3))
    hdr = a[:a.index(b"end_header")]
    body = a[a.index(b"end_header"):]
    add("ply-not-ply.ply", b"plyx\n" + a[4:], ("line", 1))
    add("ply-unknown-format.ply", a.replace(b"format ascii", b"format utf8"), ("line", 2))
    add("ply-version-2.ply", a.replace(b"1.0", b"2.0"), ("line", 2))
    add("ply-no-format.ply", a.replace(b"format ascii 1.0\n", b""), "line")
    add("ply-unknown-type.ply", a.replace(b"property float y", b"property real y"), ("line", 5))
    add("ply-float-indices.ply", a.replace(b"uchar int", b"uchar float"), ("line", 8))
    add("ply-float-list-count.ply", a.replace(b"uchar int", b"float int"), ("line", 8))
    add("ply-no-z.ply", a.replace(b"property float z\n", b"property float w\n"), ("line", 3))
    add("ply-no-vertex-indices.ply", a.replace(b"vertex_indices", b"corners"), ("line", 7))
    add("ply-duplicate-x.ply", a.replace(b"property float y", b"property float x"), ("line", 5))
    add("ply-second-vertex-element.ply", hdr + b"element vertex 0\nproperty float x\n" + body,
        ("line", 9))
    add("ply-property-before-element.ply",
        b"ply\nformat ascii 1.0\nproperty float x\n" + a[a.index(b"element"):], ("line", 3))
    add("ply-unknown-keyword.ply", hdr + b"elephant 3\n" + body, ("line", 9))
    add("ply-header-nul.ply", a.replace(b"comment", b"").replace(b"element face", b"element\0face"),
        ("line", 7))
    add("ply-header-long-line.ply", hdr + b"comment " + b"x" * 2000 + b"\n" + body, ("line", 9))
    add("ply-garbage.ply", garbage(1, 2048), ("line", 1))
    add("ply-garbage-after-format.ply", b"ply\nformat binary_little_endian 1.0\n" + garbage(2, 512),
        "line")
    add("ply-tristrips-index-out-of-range.ply",
        ply_header("ascii", nf=1, face="tristrips", index="int") +
        b"0 0 0\n1 0 0\n0 1 0\n0 0 1\n6 0 1 2 -1 3 9\n", ("line", 14))
    add("ply-binle-tristrips-negative.ply",
        ply_header("binary_little_endian", nf=1, face="tristrips", count="int", index="int") +
        b"".join(struct.pack("<3f", *v) for v in V) + struct.pack("<i", 4) +
        struct.pack("<4i", 0, 1, -2, 3), "byte")

    # ---- OBJ ----
    o = obj()
    add("obj-empty.obj", b"", None)
    add("obj-trunc-vertex.obj", o[:o.index(b"v 1 0 0") + 5], ("line", 2))
    add("obj-trunc-vertex-keyword.obj", o[:o.index(b"v 1 0 0") + 1], ("line", 2))
    add("obj-trunc-number.obj", b"v 0 0 0\nv 1 0 1e", ("line", 2))
    add("obj-trunc-face.obj", o[:-4], ("line", 8))
    add("obj-trunc-face-keyword.obj", o[:o.index(b"f 2 3 4") + 1], ("line", 8))
    add("obj-index-out-of-range.obj", obj(faces=[(1, 2, 5)]), ("line", 5))
    add("obj-index-out-of-range-later.obj", obj(faces=[(1, 2, 3), (2, 3, 9), (1, 2, 4)]),
        ("line", 6))
    add("obj-index-zero.obj", obj(faces=[(0, 1, 2)]), ("line", 5))
    add("obj-index-negative-too-far.obj", obj(faces=[(-1, -2, -5)]), ("line", 5))
    add("obj-index-2^32-1.obj", obj(faces=[(1, 2, 4294967295)]), ("line", 5))
    add("obj-index-2^64.obj", obj(faces=[(1, 2, 18446744073709551616)]), ("line", 5))
    add("obj-index-huge-negative.obj", obj(faces=[(1, 2, -99999999999999999999)]), ("line", 5))
    add("obj-face-two-corners.obj", obj(faces=[(1, 2)]), ("line", 5))
    add("obj-corner-four-parts.obj", obj(faces=[("1/1/1/1", 2, 3)]), ("line", 5))
    add("obj-corner-letter.obj", obj(faces=[("1", "2x", 3)]), ("line", 5))
    add("obj-corner-bad-texture.obj", obj(faces=[("1/a", 2, 3)]), ("line", 5))
    add("obj-vertex-two-coords.obj", b"v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ("line", 1))
    for i, word in enumerate(("nan", "inf", "-inf", "infinity", "1e999", "-NAN")):
        add(f"obj-nonfinite-{i}.obj", obj(verts=V[:2] + [(0.0, 0.0, word)] + V[3:]), ("line", 3))
    add("obj-garbage.obj", garbage(3, 2048), "line")
    add("obj-nul-in-text.obj", o[:20] + b"\0" + o[20:], "line")
    add("obj-utf16.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".encode("utf-16"), "line")

    # ---- OFF ----
    f = off()
    fw = off(wide=True)
    add("off-empty.off", b"", None)
    add("off-blank.off", b"\n \n# only a comment\n", "line")
    add("off-trunc-keyword.off", b"OF", ("line", 1))
    add("off-trunc-after-keyword.off", b"OFF\n", "line")
    add("off-trunc-counts.off", b"OFF\n4", ("line", 2))
    add("off-trunc-after-counts.off", f[:f.index(b"0\n") + 2], ("line", 2))
    add("off-trunc-vertex.off", fw[:fw.index(b"0.000000 0.000000 1.000000") + 13], ("line", 6))
    add("off-trunc-counts-check.off", fw[:fw.index(b"1.000000") + 4], ("line", 2))
    add("off-trunc-vertex-line.off", fw[:fw.index(b"0.000000\n0.000000") + 9], "line")
    add("off-trunc-face.off", fw[:-4], ("line", 10))
    add("off-trunc-face-line.off", fw[:-8], "line")
    add("off-vertices-more.off", off(nv=5), "line")
    add("off-vertices-fewer.off", off(nv=3), "line")
    add("off-faces-more.off", off(nf=5), "line")
    add("off-faces-fewer.off", off(nf=3), ("line", 10))
    add("off-count-4000000000.off", b"OFF\n4000000000 1 0\n0 0 0\n3 0 0 0\n", ("line", 2))
    add("off-face-count-4000000000.off", b"OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n", ("line", 2))
    add("off-counts-2^32-1.off", b"OFF 4294967295 4294967295 0\n", ("line", 1))
    add("off-count-2^64.off", b"OFF\n18446744073709551616 1 0\n", ("line", 2))
    add("off-count-negative.off", off(nv=-4), ("line", 2))
    add("off-polygon-size-4000000000.off", off(faces=[(0, 1, 2)] * 3 + [(0,) * 3]).replace(
        b"3 0 0 0", b"4000000000 0 0 0"), ("line", 10))
    add("off-polygon-size-two.off", off(faces=F[:1] + [(0, 1)] + F[2:], wide=True), ("line", 8))
    add("off-index-out-of-range.off", off(faces=F[:3] + [(1, 2, 4)]), ("line", 10))
    add("off-index-negative.off", off(faces=[(0, -1, 2)] + F[1:]), ("line", 7))
    add("off-index-2^32.off", off(faces=[(0, 4294967296, 2)] + F[1:]), ("line", 7))
    for i, word in enumerate(("nan", "inf", "-inf", "1e999", "NaN")):
        add(f"off-nonfinite-{i}.off", off(verts=V[:1] + [(word, 0.0, 0.0)] + V[2:]), ("line", 4))
    add("off-4off-w-zero.off", b"4OFF\n3 1 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n3 0 1 2\n", ("line", 4))
    add("off-4off-w-tiny.off", b"4OFF\n3 1 0\n0 0 0 1\n1 0 0 1e-310\n0 1 0 1\n3 0 1 2\n", ("line", 4))
    add("off-4off-overflow.off", b"4OFF\n3 1 0\n0 0 0 1\n1e308 0 0 0.01\n0 1 0 1\n3 0 1 2\n",
        ("line", 4))
    add("off-ndim-4.off", b"nOFF\n4\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n", ("line", 2))
    add("off-binary.off", b"OFF BINARY\n" + garbage(4, 64), ("line", 1))
    add("off-wrong-keyword.off", b"OFFX\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ("line", 1))
    add("off-garbage.off", garbage(5, 2048), "line")
    add("off-garbage-after-keyword.off", b"OFF\n" + garbage(6, 512), "line")

    # ---- STL ----
    s = stl_ascii()
    sb = stl_binary()
    add("stl-empty.stl", b"", None)
    add("stl-ascii-trunc-solid.stl", s[:5], ("line", 1))
    add("stl-ascii-trunc-after-solid.stl", s[:s.index(b"facet")], ("line", 2))
    add("stl-ascii-trunc-facet.stl", s[:s.index(b"facet") + 5], "line")
    add("stl-ascii-trunc-outer.stl", s[:s.index(b"outer") + 6], ("line", 3))
    add("stl-ascii-trunc-vertex.stl", s[:s.index(b"vertex 1") + 10], ("line", 6))
    add("stl-ascii-trunc-endloop.stl", s[:s.index(b"endloop") + 4], ("line", 7))
    add("stl-ascii-trunc-endfacet.stl", s[:s.index(b"endloop") + 8], ("line", 8))
    add("stl-ascii-no-endsolid.stl", s[:s.index(b"endsolid")], "line")
    add("stl-ascii-two-vertices.stl", stl_ascii([[V[0], V[1]]]), ("line", 6))
    add("stl-ascii-vertex-two-coords.stl", stl_ascii([[V[0], ("1", "0"), V[2]]]), ("line", 5))
    add("stl-ascii-missing-loop.stl", s.replace(b"outer loop", b"outer", 1), ("line", 4))
    add("stl-ascii-garbage-after.stl", s + b"garbage\n", ("line", 31))
    for i, word in enumerate(("nan", "inf", "-inf", "1e999", "-nan")):
        add(f"stl-ascii-nonfinite-{i}.stl", stl_ascii([[V[0], (word, "0", "0"), V[2]]]), ("line", 5))
    add("stl-binary-count-ffffffff.stl", stl_binary(count=0xffffffff), ("byte", 80))
    add("stl-binary-count-more.stl", stl_binary(count=5), ("byte", 80))
    add("stl-binary-count-fewer.stl", stl_binary(count=3), ("byte", 80))
    add("stl-binary-trunc-header.stl", sb[:50], ("byte", 50))
    add("stl-binary-trunc-count.stl", sb[:82], ("byte", 82))
    add("stl-binary-trunc-triangle.stl", sb[:84 + 50 + 20], ("byte", 80))
    add("stl-binary-trunc-last-byte.stl", sb[:-1], ("byte", 80))
    add("stl-binary-solid-header-trunc.stl", stl_binary(header=b"solid fake")[:-7], ("byte", 80))
    add("stl-binary-nan.stl", stl_binary(raw=b"\0" * 16 + F32_NAN + b"\0" * 16), ("byte", 84 + 12 + 16))
    add("stl-binary-inf.stl", stl_binary(raw=F32_INF + b"\0" * 32), ("byte", 84 + 12))
    add("stl-binary-neg-nan.stl", stl_binary(raw=b"\0" * 32 + b"\xff\xff\xff\xff"),
        ("byte", 84 + 12 + 32))
    add("stl-garbage.stl", garbage(8, 2048), ("byte", 80))
    add("stl-garbage-small.stl", garbage(9, 40), ("byte", 40))
    add("stl-solid-then-garbage.stl", b"solid x\n" + garbage(10, 300).replace(b"\0", b"\1"), "line")

    # ---- gzip ----
    add("gz-empty.ply.gz", b"", ("byte", 0))
    add("gz-not-gzip.ply.gz", a, ("byte", 0))
    add("gz-one-byte.ply.gz", b"\x1f", ("byte", 0))
    z = gz(a)
    add("gz-trunc-header.ply.gz", z[:6], "byte")
    add("gz-trunc-data.ply.gz", z[:len(z) // 2], "byte")
    add("gz-trunc-crc.ply.gz", z[:-6], "byte")
    add("gz-bad-crc.ply.gz", z[:-8] + bytes(b ^ 0xff for b in z[-8:-4]) + z[-4:], "byte")
    add("gz-corrupt-deflate.ply.gz", z[:10] + b"\xff" * 8 + z[18:], "byte")
    add("gz-of-empty.ply.gz", gz(b""), ("byte", 0))
    add("gz-of-broken-ply.ply.gz", gz(ply_ascii(faces=F[:3] + [(1, 2, 4)])), ("line", 17))
    add("gz-of-truncated-binary-ply.ply.gz", gz(ply_binary()[:-2]), "byte")
    add("gz-of-garbage.obj.gz", gz(garbage(11, 1024)), "line")
    add("gz-of-bad-off.off.gz", gz(off(nf=5)), "line")
    add("gz-of-bad-stl.stl.gz", gz(stl_binary(count=7)), ("byte", 80))

    # ---- files that are no mesh ----
    add("dir.ply", None, None)
    add("missing.ply", "missing", None)
    add("valid-ply-content.xyz", a, None)
    add("no-extension", a, None)
    add("dot-ply-only.", a, None)
    return c


def write(out_dir):
    """Writes every case with data into out_dir (no directory, no missing
    file); returns the case list."""
    os.makedirs(out_dir, exist_ok=True)
    all_cases = cases()
    for name, data, _ in all_cases:
        if isinstance(data, bytes):
            with open(os.path.join(out_dir, name), "wb") as f:
                f.write(data)
    return all_cases


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_bad_inputs.py OUT_DIR")
    n = len(write(sys.argv[1]))
    print(f"{n} cases under {sys.argv[1]}")
