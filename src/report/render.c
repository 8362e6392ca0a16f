/*
 * Pictures of meshes (mco_render_png, mco_render_png_memory): each mesh
 * flat-shaded with a z-buffer in an orthographic three-quarter view, the
 * edges drawn dark, faces coloured by label or by a colour of their own when
 * given, views side by side, encoded as an RGB PNG in memory (zlib's
 * deflate, one filter byte per row) and, for a file, written through the
 * atomic writer.
 */
#include "report/report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

typedef struct image {
  uint32_t width, height;
  uint8_t *rgb;
  float *depth;
} image;

/* The view: turned by yaw about y, then pitch about x, scaled to fit. */
static void project(const double *p, const double centre[3], double scale, double x0, double y0,
                    double out[3]) {
  const double cy = 0.825336, sy = 0.564642, cp = 0.921061, sp = 0.389418; /* 0.6, 0.4 rad */
  double x = p[0] - centre[0], y = p[1] - centre[1], z = p[2] - centre[2];
  double x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
  double y1 = cp * y - sp * z1, z2 = sp * y + cp * z1;
  out[0] = x0 + x1 * scale;
  out[1] = y0 - y1 * scale;
  out[2] = z2 * scale;
}

void mco_render_tight_frame(const mco_mesh *const *meshes, uint32_t count, uint32_t width,
                            uint32_t height, double frame[6]) {
  const double cy = 0.825336, sy = 0.564642, cp = 0.921061, sp = 0.389418; /* as project() */
  const double zero[3] = {0, 0, 0};
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (uint32_t k = 0; k < count; ++k)
    for (size_t i = 0; i < 3 * (size_t)meshes[k]->face_count; ++i) {
      double q[3];
      project(meshes[k]->positions + 3 * (size_t)meshes[k]->indices[i], zero, 1, 0, 0, q);
      for (int j = 0; j < 2; ++j) {
        if (q[j] < lo[j]) lo[j] = q[j];
        if (q[j] > hi[j]) hi[j] = q[j];
      }
    }
  if (!(lo[0] <= hi[0])) lo[0] = hi[0] = lo[1] = hi[1] = 0;
  /* the view's centre back in the mesh's axes (at depth 0; screen y points down) */
  double x1 = 0.5 * (lo[0] + hi[0]), y1 = -0.5 * (lo[1] + hi[1]), z2 = 0;
  double y = cp * y1 + sp * z2, z1 = -sp * y1 + cp * z2;
  double centre[3] = {cy * x1 - sy * z1, y, sy * x1 + cy * z1};
  /* a cube whose diagonal the renderer fits into the shorter side */
  double shorter = width < height ? width : height;
  double w = width ? width : 1, h = height ? height : 1;
  /* (and a twentieth more, for a margin of white around it) */
  double diagonal = 1.05 * shorter * fmax((hi[0] - lo[0]) / w, (hi[1] - lo[1]) / h);
  double half = diagonal > 0 ? 0.5 * diagonal / sqrt(3.0) : 0.5;
  for (int j = 0; j < 3; ++j) frame[j] = centre[j] - half, frame[3 + j] = centre[j] + half;
}

static void draw(image *im, const mco_mesh *m, const uint32_t *labels, const uint8_t *colours,
                 uint32_t left, uint32_t view_width, const double centre[3], double scale,
                 int edges) {
  /* edges only where the triangles are large enough on screen to show them
     (a mean of 40 square pixels): a dense mesh would be all edge */
  double total = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    const uint32_t *t = m->indices + 3 * (size_t)f;
    total += mco_triangle_area(m->positions + 3 * (size_t)t[0], m->positions + 3 * (size_t)t[1],
                               m->positions + 3 * (size_t)t[2]);
  }
  if (m->face_count && total / m->face_count * scale * scale < 40) edges = 0;
  for (uint32_t f = 0; f < m->face_count; ++f) {
    double a[3], b[3], c[3];
    const uint32_t *t = m->indices + 3 * (size_t)f;
    project(m->positions + 3 * (size_t)t[0], centre, scale, left + view_width / 2.0,
            im->height / 2.0, a);
    project(m->positions + 3 * (size_t)t[1], centre, scale, left + view_width / 2.0,
            im->height / 2.0, b);
    project(m->positions + 3 * (size_t)t[2], centre, scale, left + view_width / 2.0,
            im->height / 2.0, c);
    double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    double length = sqrt(nx * nx + ny * ny + nz * nz), area = ux * vy - uy * vx;
    if (!(length > 0) || area == 0) continue;
    double shade = 0.3 + 0.7 * fabs(nz / length), base[3] = {0.78, 0.84, 0.94};
    if (colours)
      for (int k = 0; k < 3; ++k) base[k] = colours[3 * (size_t)f + (size_t)k] / 255.0;
    else if (labels) {
      uint8_t rgb[3];
      mco_label_colour(labels[f], rgb);
      for (int k = 0; k < 3; ++k) base[k] = rgb[k] / 255.0;
    }
    double lab = hypot(b[0] - c[0], b[1] - c[1]), lca = hypot(vx, vy), lbc = hypot(ux, uy);
    double xmin = fmin(a[0], fmin(b[0], c[0])), xmax = fmax(a[0], fmax(b[0], c[0]));
    double ymin = fmin(a[1], fmin(b[1], c[1])), ymax = fmax(a[1], fmax(b[1], c[1]));
    long x0 = (long)floor(xmin), x1 = (long)ceil(xmax), y0 = (long)floor(ymin),
         y1 = (long)ceil(ymax);
    if (x0 < (long)left) x0 = (long)left;
    if (y0 < 0) y0 = 0;
    if (x1 >= (long)(left + view_width)) x1 = (long)(left + view_width) - 1;
    if (y1 >= (long)im->height) y1 = (long)im->height - 1;
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) {
        double px = x + 0.5, py = y + 0.5;
        double w1 = ((px - a[0]) * vy - (py - a[1]) * vx) / area;
        double w2 = ((py - a[1]) * ux - (px - a[0]) * uy) / area, w0 = 1 - w1 - w2;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        size_t i = (size_t)y * im->width + (size_t)x;
        float z = (float)(w0 * a[2] + w1 * b[2] + w2 * c[2]);
        if (z <= im->depth[i]) continue;
        im->depth[i] = z;
        double s = shade;
        if (edges) { /* distance to the nearest edge, in pixels */
          double d = fmin(
              w0 * fabs(area) / (lab > 0 ? lab : 1),
              fmin(w1 * fabs(area) / (lca > 0 ? lca : 1), w2 * fabs(area) / (lbc > 0 ? lbc : 1)));
          if (d < 0.6) s *= 0.35;
        }
        for (int k = 0; k < 3; ++k) im->rgb[3 * i + (size_t)k] = (uint8_t)(255 * s * base[k]);
      }
  }
}

static void put32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8), p[3] = (uint8_t)v;
}

/* Appends a chunk at p whose `size` bytes of data are already at p + 8;
   returns the end of the chunk. */
static uint8_t *png_chunk(uint8_t *p, const char *type, uint32_t size) {
  put32(p, size);
  memcpy(p + 4, type, 4);
  uLong crc = crc32(0, p + 4, 4 + size);
  put32(p + 8 + size, (uint32_t)crc);
  return p + 12 + size;
}

/* The PNG file of an image (8-bit RGB, no filter), allocated. */
static mco_result encode_png(const image *im, uint8_t **png, size_t *png_size) {
  size_t row = 3 * (size_t)im->width + 1, raw_size = row * im->height;
  uint8_t *rows = (uint8_t *)mco_alloc_array(raw_size, 1);
  uLongf packed = compressBound((uLong)raw_size);
  /* signature, IHDR (12 + 13), IDAT (12 + data), IEND (12) */
  uint8_t *out = (uint8_t *)mco_alloc_array((size_t)packed + 8 + 25 + 12 + 12, 1);
  if (!rows || !out) {
    free(rows);
    free(out);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  for (uint32_t y = 0; y < im->height; ++y) {
    rows[y * row] = 0; /* no filter */
    memcpy(rows + y * row + 1, im->rgb + 3 * (size_t)y * im->width, 3 * (size_t)im->width);
  }
  memcpy(out, "\x89PNG\r\n\x1a\n", 8);
  uint8_t *p = out + 8;
  put32(p + 8, im->width);
  put32(p + 12, im->height);
  p[16] = 8, p[17] = 2, p[18] = p[19] = p[20] = 0; /* 8-bit RGB */
  p = png_chunk(p, "IHDR", 13);
  int z = compress2(p + 8, &packed, rows, (uLong)raw_size, 6);
  free(rows);
  if (z != Z_OK) {
    free(out);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  p = png_chunk(p, "IDAT", (uint32_t)packed);
  p = png_chunk(p, "IEND", 0);
  *png = out;
  *png_size = (size_t)(p - out);
  return MCO_OK;
}

/* The picture of mco_render_png as PNG bytes; `name` (may be NULL) goes
   into the error. */
static mco_result render(const char *name, const mco_mesh *const *meshes,
                         const uint32_t *const *face_labels, uint32_t count,
                         const mco_render_options *options, uint8_t **png, size_t *png_size,
                         mco_error *error) {
  mco_render_options o;
  memset(&o, 0, sizeof o);
  if (options) o = *options;
  uint32_t vw = o.width ? o.width : MCO_DEFAULT_RENDER_WIDTH;
  uint32_t vh = o.height ? o.height : MCO_DEFAULT_RENDER_HEIGHT;
  if (!meshes || !png || !png_size || count == 0 || count > MCO_MAX_RENDER_MESHES ||
      vw > MCO_MAX_RENDER_SIZE || vh > MCO_MAX_RENDER_SIZE || vw < MCO_MIN_RENDER_SIZE ||
      vh < MCO_MIN_RENDER_SIZE || (uint64_t)vw * vh * count > ((uint64_t)1 << 26))
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1,
                    "render: 1 to %d meshes, views of %d to %d pixels a side, 2^26 pixels in all",
                    MCO_MAX_RENDER_MESHES, MCO_MIN_RENDER_SIZE, MCO_MAX_RENDER_SIZE);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (uint32_t k = 0; k < count; ++k) {
    const mco_mesh *m = meshes[k];
    if (!m || (m->face_count && (!m->indices || !m->positions)))
      return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1, "render: no mesh %u", k);
    for (size_t i = 0; i < 3 * (size_t)m->face_count; ++i) {
      if (m->indices[i] >= m->vertex_count)
        return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1,
                        "render: face %zu of mesh %u uses vertex %u of %u", i / 3, k, m->indices[i],
                        m->vertex_count);
      const double *p = m->positions + 3 * (size_t)m->indices[i];
      for (int j = 0; j < 3; ++j) {
        if (!isfinite(p[j]))
          return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1,
                          "render: vertex %u of mesh %u is not finite", m->indices[i], k);
        if (p[j] < lo[j]) lo[j] = p[j];
        if (p[j] > hi[j]) hi[j] = p[j];
      }
    }
  }
  if (o.frame) {
    for (int j = 0; j < 3; ++j)
      if (!isfinite(o.frame[j]) || !isfinite(o.frame[3 + j]) || o.frame[j] > o.frame[3 + j])
        return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, name, 0, -1,
                        "render: the frame is not a box (finite, low corner below the high)");
    for (int j = 0; j < 3; ++j) lo[j] = o.frame[j], hi[j] = o.frame[3 + j];
  }
  double centre[3], radius = 0;
  for (int j = 0; j < 3; ++j) {
    if (!(lo[j] <= hi[j])) lo[j] = hi[j] = 0; /* no face at all */
    centre[j] = 0.5 * (lo[j] + hi[j]);
    radius += (hi[j] - lo[j]) * (hi[j] - lo[j]);
  }
  radius = 0.5 * sqrt(radius);
  double scale = radius > 0 ? 0.95 * fmin(vw, vh) / (2 * radius) : 1;
  image im = {vw * count, vh, NULL, NULL};
  size_t pixels = (size_t)im.width * im.height;
  im.rgb = (uint8_t *)mco_alloc_array(3 * pixels, 1);
  im.depth = (float *)mco_alloc_array(pixels, sizeof(float));
  mco_result r = im.rgb && im.depth ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) {
    memset(im.rgb, 255, 3 * pixels);
    for (size_t i = 0; i < pixels; ++i) im.depth[i] = -HUGE_VALF;
    for (uint32_t k = 0; k < count; ++k)
      draw(&im, meshes[k], face_labels ? face_labels[k] : NULL,
           o.face_colours ? o.face_colours[k] : NULL, k * vw, vw, centre, scale, !o.no_edges);
    r = encode_png(&im, png, png_size);
  }
  if (r != MCO_OK) mco_fail(error, r, name, 0, -1, "out of memory");
  free(im.rgb);
  free(im.depth);
  return r;
}

mco_result mco_render_png_memory(const mco_mesh *const *meshes, const uint32_t *const *face_labels,
                                 uint32_t count, const mco_render_options *options, uint8_t **png,
                                 size_t *size, mco_error *error) {
  mco_error_clear(error, NULL);
  if (png) *png = NULL;
  if (size) *size = 0;
  return render(NULL, meshes, face_labels, count, options, png, size, error);
}

mco_result mco_render_png(const char *path, const mco_mesh *const *meshes,
                          const uint32_t *const *face_labels, uint32_t count,
                          const mco_render_options *options, mco_error *error) {
  mco_error_clear(error, path);
  if (!path)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1, "render: no output path");
  uint8_t *png = NULL;
  size_t size = 0;
  mco_result r = render(path, meshes, face_labels, count, options, &png, &size, error);
  if (r != MCO_OK) return r;
  r = mco_write_bytes_atomically(path, png, size, error);
  free(png);
  return r;
}
