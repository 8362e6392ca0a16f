/*
 * The working scale: the power of two by which the pipeline works on a mesh
 * whose coordinates are far from unit size (exact), and the scaling itself.
 */
#include "mesh/mesh.h"

#include <math.h>

/* Coordinates far from 1 overflow or underflow the squares and fourth
   powers of lengths the clustering sums (areas, energies): inputs whose
   largest coordinate or extent lies outside 2^-40 .. 2^40 are worked on
   scaled by a power of two (exact), chosen to bring the extent near 1,
   and the output is scaled back; 0 for every other input. */
int mco_working_scale(const mco_mesh *m) {
  /* over the vertices the faces use (a stray unused vertex far away is the
     clean-up's to drop, not a reason to shrink the mesh) */
  double most = 0, low[3] = {INFINITY, INFINITY, INFINITY},
         high[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; m->indices && i < 3 * (size_t)m->face_count; ++i) {
    uint32_t v = m->indices[i];
    if (v >= m->vertex_count) continue; /* the clean-up's to refuse */
    for (int k = 0; k < 3; ++k) {
      double x = m->positions[3 * (size_t)v + (size_t)k];
      if (!isfinite(x)) continue;
      if (fabs(x) > most) most = fabs(x);
      if (x < low[k]) low[k] = x;
      if (x > high[k]) high[k] = x;
    }
  }
  double extent = 0;
  for (int k = 0; k < 3; ++k)
    if (high[k] - low[k] > extent) extent = high[k] - low[k];
  const double limit = 1099511627776.0; /* 2^40 */
  if (!(most > 0) || (most <= limit && extent >= 1 / limit && extent <= limit)) return 0;
  int scale = -ilogb(extent > 0 && isfinite(extent) ? extent : most);
  while (scale > -1000 && ldexp(most, scale) > limit * limit) --scale;
  return scale;
}

void mco_scale_positions(double *x, size_t count, int scale) {
  for (size_t i = 0; i < count; ++i) x[i] = ldexp(x[i], scale);
}
