#!/usr/bin/env python3
"""Tests of `meshcoarsen coarsen --report` and `meshcoarsen render --clusters`,
as a user sees them: the page is one self-contained file (nothing fetched,
no script), with its four pictures as PNG data URIs that decode (zlib and
NumPy, no imaging library) and show a mesh, its SVG charts, the figures of
`compare` and of the run; headless Chromium opens it and its screenshot
shows the pictures where the page puts them; a report into a missing
folder fails before the run and leaves no file. `render --clusters`
colours the faces by the clusters of `coarsen --clusters` (many hues, far
more than without) and fails, naming the file and the property, on a mesh
that has none. One colour per cluster: every pixel of a cluster in `render
--clusters` and in the page's clusters picture is that cluster's colour in
the PLY of `--clusters`, shaded. Chromium is required: without it the test
fails."""
import base64, json, os, re, shutil, struct, subprocess, sys, tempfile, zlib

from checks import check, finish

import numpy as np

exe = sys.argv[1]
data_dir = sys.argv[2]


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


def png_image(data):
    """The pixels of an 8-bit RGB or RGBA PNG (any filter, no interlace),
    as an (h, w, 3) uint8 array; every chunk's CRC checked."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, width, height, channels = 8, b"", 0, 0, 3
    while at < len(data):
        size, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + size]
        assert zlib.crc32(kind + body) == struct.unpack(">I", data[at + 8 + size:at + 12 + size])[0]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, (depth, colour, interlace)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + size
    raw = np.frombuffer(zlib.decompress(idat), np.uint8)
    stride = width * channels
    raw = raw.reshape(height, stride + 1)
    out = np.zeros((height, stride), np.int32)
    prior = np.zeros(stride, np.int32)
    for y in range(height):
        kind, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if kind == 0:
            row = line
        elif kind == 2:
            row = (line + prior) & 255
        else:  # Sub, Average, Paeth: byte by byte
            row = np.zeros(stride, np.int32)
            for x in range(stride):
                a = row[x - channels] if x >= channels else 0
                b, c = prior[x], prior[x - channels] if x >= channels else 0
                if kind == 1:
                    pred = a
                elif kind == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else b if pb <= pc else c
                row[x] = (line[x] + pred) & 255
        out[y] = row
        prior = row
    return out.reshape(height, width, channels)[:, :, :3].astype(np.uint8)


def distinct_colours(rgb):
    flat = rgb.reshape(-1, 3).astype(np.uint32)
    return len(np.unique(flat[:, 0] << 16 | flat[:, 1] << 8 | flat[:, 2]))


def hues(rgb, background=(255, 255, 255)):
    """The number of distinct hues (of 36) among the drawn, saturated pixels."""
    px = rgb.reshape(-1, 3).astype(np.float64)
    drawn = np.any(px != background, axis=1)
    px = px[drawn]
    hi, lo = px.max(axis=1), px.min(axis=1)
    saturated = (hi - lo) > 0.25 * np.maximum(hi, 1)
    px, hi, lo = px[saturated], hi[saturated], lo[saturated]
    if not len(px):
        return 0
    r, g, b = px[:, 0], px[:, 1], px[:, 2]
    d = hi - lo
    h = np.where(hi == r, (g - b) / d % 6, np.where(hi == g, (b - r) / d + 2, (r - g) / d + 4))
    return len(np.unique((h * 6).astype(int)))


def read_cluster_ply(path):
    """The per-face cluster ids and colours of the PLY `coarsen --clusters`
    writes (binary little-endian: positions, then per face a uchar count,
    three indices, the cluster and its red, green and blue)."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    vertices = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    faces = int(next(l for l in header if l.startswith("element face")).split()[2])
    real = "<f4" if "property float x" in header else "<f8"
    index = "<u4" if any(l.endswith("uint vertex_indices") for l in header) else "<i4"
    face = np.dtype([("n", "u1"), ("v", index, 3), ("cluster", "<u4"), ("rgb", "u1", 3)])
    at = end + vertices * 3 * np.dtype(real).itemsize
    f = np.frombuffer(data, face, faces, at)
    return f["cluster"], f["rgb"]


def shaded_from(rgb, colours, background=(255, 255, 255)):
    """The share of the drawn pixels of `rgb` that are one of `colours`
    (k, 3) times a shade s in (0, 1] (the renderer's truncation: within
    1.5 of it on every channel)."""
    px = rgb.reshape(-1, 3).astype(np.float64)
    px = px[np.any(px != background, axis=1) & (px.max(axis=1) >= 40)]
    c = colours.astype(np.float64)
    s = (px @ c.T) / (c * c).sum(axis=1)  # the best shade of each colour for each pixel
    error = np.abs(px[:, None, :] - s[:, :, None] * c[None, :, :]).max(axis=2)
    fits = (error <= 1.5) & (s <= 1.0 + 1e-9)
    return fits.any(axis=1).mean() if len(px) else 0.0


chromium = shutil.which("chromium") or shutil.which("chromium-browser")
check("chromium is installed (scripts/setup.sh installs it)", chromium is not None,
      "apt-get install -y chromium")

bunny = os.path.join(data_dir, "meshes", "bunny.ply")
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "bunny_2000.ply")
    page_path = os.path.join(tmp, "bunny.html")
    clusters = os.path.join(tmp, "clusters.ply")
    p = run("coarsen", bunny, out, "-n", "2000", "--report", page_path, "--clusters", clusters,
            "--json")
    check("coarsen --report exits 0", p.returncode == 0, p.stderr)
    d = json.loads(p.stdout) if p.returncode == 0 else {}
    html = open(page_path, encoding="utf-8").read() if os.path.exists(page_path) else ""
    check("the page is written", len(html) > 10000, str(len(html)))
    check("no temporary file is left", not [f for f in os.listdir(tmp) if ".tmp-" in f])

    # self-contained: nothing fetched, nothing run
    check("no http:// or https:// reference", not re.search(r"https?://", html, re.I))
    check("no script", "<script" not in html.lower())
    check("no external resource",
          not re.search(r"""(src|href)\s*=\s*["'](?!data:|#)""", html, re.I)
          and "@import" not in html and "url(" not in html.replace("url(#ramp)", ""))
    check("the title names the input and n",
          re.search(r"<title>bunny\.ply to 2,000 vertices", html) is not None
          and re.search(r"<h1>bunny\.ply &rarr; 2,000 vertices</h1>", html) is not None)

    # four pictures: PNG data URIs that decode and show a mesh
    uris = re.findall(r'<img[^>]*src="data:image/png;base64,([A-Za-z0-9+/=]+)"', html)
    check("four embedded PNG pictures", len(uris) == 4, str(len(uris)))
    images = []
    for k, uri in enumerate(uris):
        try:
            rgb = png_image(base64.b64decode(uri, validate=True))
        except Exception as e:  # a broken picture is a failure, not a crash
            check(f"picture {k} decodes", False, repr(e))
            continue
        images.append(rgb)
        drawn = np.any(rgb != 255, axis=2).mean()
        check(f"picture {k} decodes and shows a mesh ({rgb.shape[1]}x{rgb.shape[0]}, "
              f"{drawn:.0%} drawn, {distinct_colours(rgb)} colours)",
              0.15 < drawn < 0.9 and distinct_colours(rgb) > 200 and rgb.std() > 20)
    if len(images) == 4:
        check("the clusters picture has many hues, the input's few",
              hues(images[1]) >= 20 and hues(images[0]) <= 3, f"{hues(images[1])} {hues(images[0])}")
        check("the distance picture has the ramp's hues", hues(images[3]) >= 4, str(hues(images[3])))
        same = [np.any(im != 255, axis=2) for im in images]
        overlap = (same[0] & same[2]).sum() / max(same[0].sum(), 1)
        check("input and output are drawn in one view", overlap > 0.85, f"{overlap:.2f}")

    # charts as inline SVG, and the legend
    svgs = re.findall(r"<svg[^>]*>.*?</svg>", html, re.S)
    histograms = [s for s in svgs if 'class="histogram"' in s]
    check("three SVG histograms (angle, Q, valence)", len(histograms) == 3, str(len(histograms)))
    titles = ["Smallest angle", "Quality Q", "Valence of interior vertices"]
    check("the histograms are the angle's, Q's and valence's",
          all(t in h for t, h in zip(titles, histograms)))
    check("each histogram has bars", all(h.count("<rect") >= 3 for h in histograms))
    check("a legend of the distance colours in % of the diagonal",
          'class="legend"' in html and "bounding-box diagonal" in html and "linearGradient" in html)

    # the tables: compare's figures and the run's
    p = run("compare", bunny, out, "--json")
    c = json.loads(p.stdout) if p.returncode == 0 else {}
    for key, text in (("q_mean", "mean %.4f" % c.get("q_mean", -1)),
                      ("hausdorff_pct", "%.4f%% of the diagonal" % c.get("hausdorff_pct", -1)),
                      ("rms_pct", "%.4f%%" % c.get("rms_pct", -1)),
                      ("pct_angle_below_30", "%.3f%% of triangles below 30" % c.get("pct_angle_below_30", -1))):
        check(f"the page has compare's {key} ({text})", text in html)
    check("the page has the run's figures",
          d and re.search(r"\b%d pass(es)?\b" % d["passes"], html) is not None and "seconds" in html
          and "changes of topology" in html and "energy" in html)

    # headless Chromium: the page renders, the pictures are where they are
    if chromium:
        shot = os.path.join(tmp, "shot.png")
        profile = os.path.join(tmp, "profile")

        # the virtual time budget: the screenshot waits until the page has
        # decoded and painted everything; on a loaded machine a part can
        # still be caught before it was drawn, so a screenshot that misses
        # one is taken again (three times at most), the checks on the last
        def screenshot():
            p = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu",
                                "--hide-scrollbars", "--virtual-time-budget=10000",
                                f"--user-data-dir={profile}",
                                f"--screenshot={shot}", "--window-size=1400,1900",
                                "file://" + page_path], capture_output=True, text=True, timeout=180)
            ok = p.returncode == 0 and os.path.exists(shot)
            return p, (png_image(open(shot, "rb").read()) if ok else None)

        def layout(s):
            """What the screenshot shows: the pictures drawn in each third of
            their row, the clusters' hues, the share of the lower half drawn."""
            band = s[200:620]  # the three images side by side near the top
            thirds = [band[:, x0:x0 + 440] for x0 in (30, 480, 935)]
            # the cards are white, the meshes coloured or grey-blue over them
            drawn = [np.any(np.abs(t.astype(int) - 255) > 24, axis=2).mean() for t in thirds]
            below = s[1150:1900]
            lower = np.any(np.abs(below.astype(int) - s[5, 5].astype(int)) > 30, axis=2).mean()
            return drawn, hues(thirds[1]), lower

        for attempt in range(3):
            p, s = screenshot()
            if s is None:
                break
            drawn, colours, lower = layout(s)
            if all(x > 0.12 for x in drawn) and colours >= 20 and lower > 0.05:
                break
            print("  (screenshot %d: pictures %s, hues %d, lower half %.3f: taken again)"
                  % (attempt + 1, [round(x, 2) for x in drawn], colours, lower))
        check("chromium takes a screenshot of the page", s is not None, p.stderr[-2000:])
        if s is not None:
            check("the screenshot is not blank", distinct_colours(s) > 1000 and s.std() > 10,
                  str(distinct_colours(s)))
            check("the screenshot shows the three pictures side by side",
                  all(x > 0.12 for x in drawn), str([round(x, 2) for x in drawn]))
            check("the clusters picture is colourful in the screenshot", colours >= 20, str(colours))
            check("the lower half shows the charts and tables", lower > 0.05, "%.3f" % lower)

    # a report into a folder that does not exist: fails before the run, no file
    missing_dir = os.path.join(tmp, "no_such_dir")
    never = os.path.join(tmp, "never.ply")
    p = run("coarsen", bunny, never, "-n", "2000", "--report", os.path.join(missing_dir, "r.html"))
    check("--report into a missing folder exits 4 and names it",
          p.returncode == 4 and "r.html" in p.stderr, f"{p.returncode} {p.stderr}")
    check("... and leaves no file", not os.path.exists(missing_dir) and not os.path.exists(never))
    p = run("coarsen", bunny, never, "-n", "2000", "--report", os.path.join(tmp, "r.pdf"))
    check("--report to a file that is not .html is a usage error",
          p.returncode == 2 and not os.path.exists(never))

    # one colour per cluster: the PLY's, the renderer's and the page's
    small_out = os.path.join(tmp, "bunny_40.ply")
    small_clusters = os.path.join(tmp, "clusters_40.ply")
    small_page = os.path.join(tmp, "bunny_40.html")
    small_png = os.path.join(tmp, "clusters_40.png")
    p = run("coarsen", bunny, small_out, "-n", "40", "--clusters", small_clusters, "--report",
            small_page)
    q = run("render", small_clusters, small_png, "--clusters", "--size", "400x300")
    ok = p.returncode == 0 and q.returncode == 0
    check("coarsen to 40 with --clusters and --report, and render --clusters, exit 0", ok,
          p.stderr + q.stderr)
    if ok:
        ids, rgb = read_cluster_ply(small_clusters)
        table = {}
        for i, c in zip(ids.tolist(), map(tuple, rgb.tolist())):
            table.setdefault(i, set()).add(c)
        check("the PLY gives each of the 40 clusters one colour",
              len(table) == 40 and all(len(c) == 1 for c in table.values()), str(len(table)))
        colours = np.array(sorted({next(iter(c)) for c in table.values()}), np.uint8)
        check("... and the 40 clusters tell apart (at least 36 colours)", len(colours) >= 36,
              str(len(colours)))
        rendered = png_image(open(small_png, "rb").read())
        share = shaded_from(rendered, colours)
        check(f"render --clusters shades the PLY's colours ({share:.1%} of the pixels)",
              share > 0.99)
        page = open(small_page, encoding="utf-8").read()
        uris = re.findall(r'<img[^>]*src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
        if len(uris) == 4:
            share = shaded_from(png_image(base64.b64decode(uris[1])), colours)
            check(f"the page's clusters picture shades the PLY's colours ({share:.1%})",
                  share > 0.99)
        else:
            check("the small page has four pictures", False, str(len(uris)))

    # render --clusters
    plain_png = os.path.join(tmp, "plain.png")
    clusters_png = os.path.join(tmp, "clusters.png")
    p1 = run("render", clusters, plain_png, "--size", "400x300")
    p2 = run("render", clusters, clusters_png, "--size", "400x300", "--clusters")
    ok = p1.returncode == 0 and p2.returncode == 0
    check("render --clusters exits 0", ok, p1.stderr + p2.stderr)
    if ok:
        plain, coloured = png_image(open(plain_png, "rb").read()), png_image(open(clusters_png, "rb").read())
        check(f"render --clusters colours the clusters ({hues(coloured)} hues against {hues(plain)})",
              hues(coloured) >= 20 and hues(coloured) >= 5 * max(hues(plain), 1))
    pair_png = os.path.join(tmp, "pair.png")
    p = run("render", out, pair_png, "--compare", clusters, "--clusters", "--size", "300x200")
    ok = p.returncode == 0 and os.path.exists(pair_png)
    if ok:
        pair = png_image(open(pair_png, "rb").read())
        left, right = pair[:, :300], pair[:, 300:]
        ok = hues(right) >= 20 and hues(left) <= 3
    check("render --compare --clusters: each side its own clusters (the output has none)", ok,
          p.stderr)
    no_png = os.path.join(tmp, "no.png")
    p = run("render", out, no_png, "--clusters")
    check("render --clusters of a mesh without them exits 3, names the file and the property",
          p.returncode == 3 and "bunny_2000.ply" in p.stderr and "'cluster'" in p.stderr
          and not os.path.exists(no_png), p.stderr)
    p = run("render", os.path.join(data_dir, "meshes", "bunny_lowpoly.ply"), no_png, "--clusters",
            "--compare", out)
    check("render --compare --clusters with no clusters on either side exits 3",
          p.returncode == 3 and "neither" in p.stderr and not os.path.exists(no_png), p.stderr)

finish()
