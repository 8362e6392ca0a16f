// A mesh drawn into a canvas by the page itself: an orthographic view of
// its bounding box turned by yaw and pitch and scaled by zoom, flat-shaded
// triangles (lit from the eye, both sides) through a depth buffer, and
// optionally the edges of the triangles (pixels within a pixel of a
// triangle's side darkened), where the triangles are large enough on the
// screen for them to be seen. No GPU is needed, so it draws the same in a
// headless browser.

export function bounds(positions) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3)
    for (let k = 0; k < 3; ++k) {
      const v = positions[i + k];
      if (v < lo[k]) lo[k] = v;
      if (v > hi[k]) hi[k] = v;
    }
  const center = lo.map((v, k) => (v + hi[k]) / 2);
  const radius = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
  return { center, radius };
}

// The mean length in pixels of the edges of (a sample of) the triangles.
function meanEdge(sx, sy, indices) {
  const faces = indices.length / 3, step = Math.max(1, Math.floor(faces / 2000));
  let total = 0, count = 0;
  for (let f = 0; f < faces; f += step) {
    const a = indices[3 * f], b = indices[3 * f + 1];
    total += Math.hypot(sx[a] - sx[b], sy[a] - sy[b]);
    ++count;
  }
  return count ? total / count : 0;
}

// view: {center, radius, yaw, pitch, zoom}; colour: [r, g, b] in 0..255.
export function draw(canvas, mesh, view, colour, edges) {
  const width = canvas.width, height = canvas.height;
  const context = canvas.getContext('2d');
  const image = context.createImageData(width, height);
  const pixels = new Uint32Array(image.data.buffer);
  pixels.fill(0xfff4f1ee); // the background, ABGR
  if (!mesh) {
    context.putImageData(image, 0, 0);
    return;
  }
  const depth = new Float32Array(width * height).fill(Infinity);
  const { positions, indices } = mesh;
  const count = positions.length / 3;
  const sx = new Float32Array(count), sy = new Float32Array(count), sz = new Float32Array(count);
  const cy = Math.cos(view.yaw), syaw = Math.sin(view.yaw);
  const cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
  const scale = ((view.zoom || 1) * 0.95 * Math.min(width, height)) / (2 * view.radius);
  const [c0, c1, c2] = view.center;
  for (let v = 0; v < count; ++v) {
    const x = positions[3 * v] - c0, y = positions[3 * v + 1] - c1, z = positions[3 * v + 2] - c2;
    const x1 = cy * x + syaw * z, z1 = -syaw * x + cy * z; // yaw about y
    const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1; // pitch about x
    sx[v] = width / 2 + x1 * scale;
    sy[v] = height / 2 - y2 * scale;
    sz[v] = z2;
  }
  const [r, g, b] = colour;
  if (edges && meanEdge(sx, sy, indices) < 5) edges = false; // they would hide the surface
  for (let f = 0; f < indices.length; f += 3) {
    const a = indices[f], bb = indices[f + 1], c = indices[f + 2];
    const ax = sx[a], ay = sy[a], bx = sx[bb], by = sy[bb], cx = sx[c], cyy = sy[c];
    const area = (bx - ax) * (cyy - ay) - (by - ay) * (cx - ax);
    if (area === 0) continue;
    // the light: |normal . eye| of the triangle in view space
    const ux = (bx - ax) / scale, uy = (by - ay) / scale, uz = sz[bb] - sz[a];
    const vx = (cx - ax) / scale, vy = (cyy - ay) / scale, vz = sz[c] - sz[a];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const light = 0.3 + 0.7 * Math.abs(nz) / (Math.hypot(nx, ny, nz) || 1);
    const fill = 0xff000000 | (Math.round(b * light) << 16) | (Math.round(g * light) << 8) | Math.round(r * light);
    const line = 0xff000000 | (Math.round(b * light * 0.55) << 16) | (Math.round(g * light * 0.55) << 8) | Math.round(r * light * 0.55);
    const x0 = Math.max(0, Math.floor(Math.min(ax, bx, cx))), x9 = Math.min(width - 1, Math.ceil(Math.max(ax, bx, cx)));
    const y0 = Math.max(0, Math.floor(Math.min(ay, by, cyy))), y9 = Math.min(height - 1, Math.ceil(Math.max(ay, by, cyy)));
    const inv = 1 / area;
    const la = edges ? Math.hypot(cx - bx, cyy - by) : 1, lb = edges ? Math.hypot(ax - cx, ay - cyy) : 1, lc = edges ? Math.hypot(bx - ax, by - ay) : 1;
    for (let y = y0; y <= y9; ++y) {
      const py = y + 0.5;
      for (let x = x0; x <= x9; ++x) {
        const px = x + 0.5;
        const wa = ((bx - px) * (cyy - py) - (by - py) * (cx - px)) * inv;
        const wb = ((cx - px) * (ay - py) - (cyy - py) * (ax - px)) * inv;
        const wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const z = -(wa * sz[a] + wb * sz[bb] + wc * sz[c]); // the eye is at +z
        const at = y * width + x;
        if (z >= depth[at]) continue;
        depth[at] = z;
        let near = false;
        if (edges) {
          const s = Math.abs(area);
          near = wa * s < 0.6 * la || wb * s < 0.6 * lb || wc * s < 0.6 * lc;
        }
        pixels[at] = near ? line : fill;
      }
    }
  }
  context.putImageData(image, 0, 0);
}
