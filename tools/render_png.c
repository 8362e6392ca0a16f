/*
 * render_png MESH OUT.png [YAW PITCH [WIRE]]: a developer's look at a mesh. Reads any
 * format meshcoarsen reads, draws it flat-shaded with a z-buffer (orthographic view
 * turned by YAW then PITCH radians; edges darkened when WIRE is 1, the default) into
 * a 1200 x 800 PNG written with zlib. Not installed; built as tools/render_png.
 */
#include "meshcoarsen.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
static void put32(unsigned char *p, unsigned v) {
  p[0] = v >> 24;
  p[1] = v >> 16;
  p[2] = v >> 8;
  p[3] = v;
}
static void chunk(FILE *f, const char *t, const unsigned char *d, unsigned n) {
  unsigned char h[8];
  put32(h, n);
  memcpy(h + 4, t, 4);
  fwrite(h, 1, 8, f);
  if (n) fwrite(d, 1, n, f);
  unsigned c = crc32(0, (const unsigned char *)t, 4);
  c = crc32(c, d, n);
  put32(h, c);
  fwrite(h, 1, 4, f);
}
int main(int argc, char **argv) {
  mco_mesh m;
  mco_error e;
  if (mco_read(argv[1], &m, &e)) {
    puts(e.message);
    return 1;
  }
  int W = 1200, H = 800;
  double yaw = argc > 3 ? atof(argv[3]) : 0.6, pitch = argc > 4 ? atof(argv[4]) : 0.5;
  int wire = argc > 5 ? atoi(argv[5]) : 1;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (uint32_t v = 0; v < m.vertex_count; v++)
    for (int k = 0; k < 3; k++) {
      double x = m.positions[3 * v + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  double c[3], r = 0;
  for (int k = 0; k < 3; k++) {
    c[k] = (lo[k] + hi[k]) / 2;
    r += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  r = sqrt(r) / 2;
  double *P = malloc(sizeof(double) * 3 * m.vertex_count);
  double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch);
  for (uint32_t v = 0; v < m.vertex_count; v++) {
    double x = m.positions[3 * v] - c[0], y = m.positions[3 * v + 1] - c[1],
           z = m.positions[3 * v + 2] - c[2];
    double x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
    double y1 = cp * y - sp * z1, z2 = sp * y + cp * z1;
    double s = 0.95 * H / (2 * r);
    P[3 * v] = W / 2 + x1 * s;
    P[3 * v + 1] = H / 2 - y1 * s;
    P[3 * v + 2] = z2;
  }
  float *zb = malloc(sizeof(float) * W * H);
  unsigned char *img = malloc(W * H * 3);
  for (int i = 0; i < W * H; i++) {
    zb[i] = -1e30f;
    img[3 * i] = img[3 * i + 1] = img[3 * i + 2] = 255;
  }
  for (uint32_t f = 0; f < m.face_count; f++) {
    double *a = P + 3 * m.indices[3 * f], *b = P + 3 * m.indices[3 * f + 1],
           *d = P + 3 * m.indices[3 * f + 2];
    double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2], vx = d[0] - a[0], vy = d[1] - a[1],
           vz = d[2] - a[2];
    double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    double nl = sqrt(nx * nx + ny * ny + nz * nz);
    if (nl == 0) continue;
    double shade = fabs(nz / nl);
    shade = 0.25 + 0.75 * shade;
    double area = ux * vy - uy * vx;
    if (area == 0) continue;
    int x0 = floor(fmin(a[0], fmin(b[0], d[0]))), x1 = ceil(fmax(a[0], fmax(b[0], d[0]))),
        y0 = floor(fmin(a[1], fmin(b[1], d[1]))), y1 = ceil(fmax(a[1], fmax(b[1], d[1])));
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 >= W) x1 = W - 1;
    if (y1 >= H) y1 = H - 1;
    for (int y = y0; y <= y1; y++)
      for (int x = x0; x <= x1; x++) {
        double px = x + 0.5, py = y + 0.5;
        double w1 = ((px - a[0]) * vy - (py - a[1]) * vx) / area,
               w2 = ((py - a[1]) * ux - (px - a[0]) * uy) / area, w0 = 1 - w1 - w2;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        double z = w0 * a[2] + w1 * b[2] + w2 * d[2];
        int i = y * W + x;
        if (z <= zb[i]) continue;
        zb[i] = z;
        double edge = fmin(w0 * fabs(area) / hypot(b[0] - d[0], b[1] - d[1]),
                           fmin(w1 * fabs(area) / hypot(vx, vy), w2 * fabs(area) / hypot(ux, uy)));
        double s = shade;
        if (wire && edge < 0.6) s *= 0.35;
        img[3 * i] = (unsigned char)(s * 200);
        img[3 * i + 1] = (unsigned char)(s * 215);
        img[3 * i + 2] = (unsigned char)(s * 240);
      }
  }
  size_t rl = W * 3 + 1;
  unsigned char *raw = malloc(rl * H);
  for (int y = 0; y < H; y++) {
    raw[y * rl] = 0;
    memcpy(raw + y * rl + 1, img + y * W * 3, W * 3);
  }
  uLongf zl = compressBound(rl * H);
  unsigned char *z = malloc(zl);
  compress2(z, &zl, raw, rl * H, 6);
  FILE *fo = fopen(argv[2], "wb");
  fwrite("\x89PNG\r\n\x1a\n", 1, 8, fo);
  unsigned char ih[13];
  put32(ih, W);
  put32(ih + 4, H);
  ih[8] = 8;
  ih[9] = 2;
  ih[10] = ih[11] = ih[12] = 0;
  chunk(fo, "IHDR", ih, 13);
  chunk(fo, "IDAT", z, zl);
  chunk(fo, "IEND", NULL, 0);
  fclose(fo);
  return 0;
}
