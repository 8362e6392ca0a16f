/*
 * One colour per cluster, wherever clusters are shown: the colour the PLY of
 * `coarsen --clusters` stores for each face, the base colour `render
 * --clusters` shades, and the clusters' picture of the report page.
 */
#include "common/common.h"

void mco_label_colour(uint32_t label, uint8_t rgb[3]) {
  /* spread around the hue circle (Knuth's multiplicative hash of the label:
     neighbouring labels far apart), between 0.45 and 0.95 of full
     intensity: saturated enough to tell apart, light enough for the
     renderer's dark edges to show on them */
  uint32_t h = label * 2654435761u;
  double hue = (h >> 8) / 16777216.0 * 6.0;
  int sector = (int)hue;
  double f = hue - sector, lo = 0.45, hi = 0.95, mid = lo + (hi - lo) * f,
         down = hi - (hi - lo) * f;
  double table[6][3] = {{hi, mid, lo},  {down, hi, lo}, {lo, hi, mid},
                        {lo, down, hi}, {mid, lo, hi},  {hi, lo, down}};
  for (int k = 0; k < 3; ++k) rgb[k] = (uint8_t)(255 * table[sector % 6][k] + 0.5);
}
