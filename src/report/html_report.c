/*
 * A coarsening's report as one self-contained web page
 * (mco_write_report_html): no script and nothing fetched. Four pictures
 * made by the renderer in one view (the input, its clusters, the output, and
 * the output coloured by each triangle's distance to the input, exact
 * closest points through the measures' hierarchy, mesh/bvh.c) as PNG data URIs; the
 * colour ramp's legend and the histograms of the output's smallest angles,
 * Q and interior valences, and the energy per pass, as inline SVG; the
 * measures of `compare` and the run's figures as tables. The page is
 * composed in memory and written through the atomic writer.
 */
#define _POSIX_C_SOURCE 200809L
#include "report/report.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { VIEW_WIDTH = 640, VIEW_HEIGHT = 520, DISTANCE_POINTS = 7 };

/* ---- text helpers ---- */

static void put_escaped(FILE *f, const char *s) {
  for (; s && *s; ++s) {
    switch (*s) {
      case '&': fputs("&amp;", f); break;
      case '<': fputs("&lt;", f); break;
      case '>': fputs("&gt;", f); break;
      case '"': fputs("&quot;", f); break;
      case '\'': fputs("&#39;", f); break;
      default: fputc(*s, f);
    }
  }
}

/* A count with thousands separators ("69,451") into buf (32 bytes). */
static const char *count_text(char *buf, uint64_t v) {
  char digits[24];
  int n = snprintf(digits, sizeof digits, "%llu", (unsigned long long)v), o = 0;
  for (int i = 0; i < n; ++i) {
    if (i && (n - i) % 3 == 0) buf[o++] = ',';
    buf[o++] = digits[i];
  }
  buf[o] = 0;
  return buf;
}

static const char *base_name(const char *path) {
  if (!path) return "mesh";
  const char *slash = strrchr(path, '/');
  return slash ? slash + 1 : path;
}

static void put_base64(FILE *f, const uint8_t *data, size_t size) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  char quad[4];
  for (size_t i = 0; i < size; i += 3) {
    uint32_t v = (uint32_t)data[i] << 16;
    if (i + 1 < size) v |= (uint32_t)data[i + 1] << 8;
    if (i + 2 < size) v |= data[i + 2];
    quad[0] = table[(v >> 18) & 63];
    quad[1] = table[(v >> 12) & 63];
    quad[2] = i + 1 < size ? table[(v >> 6) & 63] : '=';
    quad[3] = i + 2 < size ? table[v & 63] : '=';
    fwrite(quad, 1, 4, f);
  }
}

/* ---- the distance colour ramp: blue (on the input) to red (farthest) ---- */

static const double ramp[5][3] = {
    {44, 123, 182}, {171, 217, 233}, {255, 255, 191}, {253, 174, 97}, {215, 25, 28}};

static void ramp_colour(double t, uint8_t rgb[3]) {
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  double x = t * 4;
  int i = x >= 4 ? 3 : (int)x;
  double f = x - i;
  for (int k = 0; k < 3; ++k)
    rgb[k] = (uint8_t)(ramp[i][k] + (ramp[i + 1][k] - ramp[i][k]) * f + 0.5);
}

/* ---- pictures ---- */

/* One picture as an <img> of a PNG data URI inside a <figure>. */
static mco_result put_picture(FILE *f, const mco_mesh *mesh, const uint32_t *labels,
                              const uint8_t *colours, const double frame[6], const char *alt,
                              const char *caption, mco_error *error) {
  /* the distance colours without edges, which would darken them */
  mco_render_options o;
  memset(&o, 0, sizeof o);
  o.width = VIEW_WIDTH;
  o.height = VIEW_HEIGHT;
  o.frame = frame;
  o.face_colours = colours ? &colours : NULL;
  o.no_edges = colours != NULL;
  uint8_t *png = NULL;
  size_t size = 0;
  const mco_mesh *views[1] = {mesh};
  const uint32_t *label_views[1] = {labels};
  mco_result r =
      mco_render_png_memory(views, labels ? label_views : NULL, 1, &o, &png, &size, error);
  if (r != MCO_OK) return r;
  fprintf(f, "<figure><img class=\"view\" width=\"%d\" height=\"%d\" alt=\"", VIEW_WIDTH,
          VIEW_HEIGHT);
  put_escaped(f, alt);
  fputs("\" src=\"data:image/png;base64,", f);
  put_base64(f, png, size);
  fputs("\"><figcaption>", f);
  fputs(caption, f); /* already HTML */
  fputs("</figcaption></figure>\n", f);
  free(png);
  return MCO_OK;
}

/* ---- charts ---- */

/* What a histogram shows: `title`, the mean (followed by `unit`) over the
   count of `what`, values over [lo, hi) in `bins` bins (values at hi go
   into the last), the x axis labelled every `tick` with `tick_format` and
   named `axis`; `marker` >= lo draws a dashed line there; integer bins
   (labels under the bars) when `integer`. */
typedef struct histogram {
  const char *title, *unit, *what, *axis, *tick_format;
  double lo, hi, tick, marker;
  int bins, integer;
} histogram;

/* The histogram `h` of `count` values, as an inline SVG. */
static void put_histogram(FILE *f, const histogram *spec, const double *values, size_t count) {
  const char *title = spec->title, *unit = spec->unit, *what = spec->what, *axis = spec->axis,
             *tick_format = spec->tick_format;
  double lo = spec->lo, hi = spec->hi, tick = spec->tick, marker = spec->marker;
  int bins = spec->bins, integer = spec->integer;
  uint64_t counts[128];
  memset(counts, 0, sizeof counts);
  if (bins > 128) bins = 128;
  if (bins < 1) bins = 1;
  uint64_t used = 0;
  double sum = 0;
  for (size_t i = 0; i < count; ++i) {
    double v = values[i];
    if (!(v >= lo - 1e-12) || !(v <= hi + 1e-12)) continue;
    int b = (int)((v - lo) / (hi - lo) * bins);
    b = b < 0 ? 0 : b >= bins ? bins - 1 : b;
    ++counts[b];
    ++used;
    sum += v;
  }
  uint64_t top = 1;
  for (int b = 0; b < bins; ++b)
    if (counts[b] > top) top = counts[b];
  const double W = 360, H = 230, left = 44, right = 10, upper = 46, lower = 38;
  double pw = W - left - right, ph = H - upper - lower, bw = pw / bins;
  char a[32];
  fprintf(f,
          "<svg class=\"histogram\" viewBox=\"0 0 %.0f %.0f\" width=\"%.0f\" height=\"%.0f\" "
          "role=\"img\" aria-label=\"",
          W, H, W, H);
  put_escaped(f, title);
  fputs("\">\n<text x=\"4\" y=\"16\" class=\"chart-title\">", f);
  put_escaped(f, title);
  fputs("</text>\n", f);
  fprintf(f, "<text x=\"4\" y=\"33\" class=\"chart-note\">mean %.3g%s over %s %s</text>\n",
          used ? sum / used : 0, unit, count_text(a, used), what);
  for (int g = 1; g <= 4; ++g) { /* gridlines at quarters of the tallest bar */
    double y = upper + ph - ph * g / 4.0;
    fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>\n", left,
            left + pw, y, y);
  }
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"end\">%s</text>\n", left - 4,
          upper + 4, count_text(a, top));
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"end\">0</text>\n", left - 4,
          upper + ph + 4);
  for (int b = 0; b < bins; ++b) {
    if (!counts[b]) continue;
    double h = ph * (double)counts[b] / (double)top;
    fprintf(f,
            "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" class=\"bar\">"
            "<title>%s</title></rect>\n",
            left + b * bw + (integer ? bw * 0.15 : 0.5), upper + ph - h,
            integer ? bw * 0.7 : (bw > 1.5 ? bw - 1 : bw), h, count_text(a, counts[b]));
  }
  fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" class=\"axis-line\"/>\n", left,
          left + pw, upper + ph, upper + ph);
  int ticks = (int)((hi - lo) / tick + 1e-9);
  for (int i = 0; i <= ticks; ++i) {
    double t = lo + i * tick;
    if (integer && i == ticks) break;
    double x = left + (t - lo) / (hi - lo) * pw + (integer ? bw / 2 : 0);
    char label[32];
    snprintf(label, sizeof label, tick_format, t);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"middle\">%s</text>\n", x,
            upper + ph + 15, label);
  }
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"middle\">", left + pw / 2,
          H - 4);
  put_escaped(f, axis);
  fputs("</text>\n", f);
  if (marker >= lo) {
    double x = left + (marker - lo) / (hi - lo) * pw;
    fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" class=\"marker\"/>\n", x, x,
            upper - 4, upper + ph);
  }
  fputs("</svg>\n", f);
}

/* The legend of the distance colours: a gradient bar from 0 to `top` %. */
static void put_legend(FILE *f, double top) {
  const double W = 400, H = 58, left = 14, right = 14, bar = 14;
  fprintf(f,
          "<svg class=\"legend\" viewBox=\"0 0 %.0f %.0f\" width=\"%.0f\" height=\"%.0f\" "
          "role=\"img\" aria-label=\"distance colours\">\n<defs><linearGradient id=\"ramp\">",
          W, H, W, H);
  for (int i = 0; i < 5; ++i)
    fprintf(f, "<stop offset=\"%d%%\" stop-color=\"#%02x%02x%02x\"/>", 25 * i, (int)ramp[i][0],
            (int)ramp[i][1], (int)ramp[i][2]);
  fputs("</linearGradient></defs>\n", f);
  fprintf(f,
          "<text x=\"%.0f\" y=\"12\" class=\"axis\">distance to the input, %% of its "
          "bounding-box diagonal</text>\n",
          left);
  fprintf(f,
          "<rect x=\"%.0f\" y=\"18\" width=\"%.0f\" height=\"%.0f\" fill=\"url(#ramp)\" "
          "stroke=\"#999\" stroke-width=\"0.5\"/>\n",
          left, W - left - right, bar);
  for (int i = 0; i <= 4; ++i) {
    double x = left + (W - left - right) * i / 4.0;
    fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.0f\" y2=\"%.0f\" class=\"axis-line\"/>\n", x,
            x, 18 + bar, 22 + bar);
    fprintf(f, "<text x=\"%.1f\" y=\"%.0f\" class=\"axis\" text-anchor=\"%s\">%.3g%%</text>\n", x,
            36 + bar,
            i == 0   ? "start"
            : i == 4 ? "end"
                     : "middle",
            top * i / 4.0);
  }
  fputs("</svg>\n", f);
}

/* The energy before the minimisation and after each of its passes,
   relative to the first, as a line. */
static void put_energy(FILE *f, double initial, const double *energy, uint32_t passes) {
  const double W = 360, H = 230, left = 44, right = 10, upper = 46, lower = 38;
  double pw = W - left - right, ph = H - upper - lower, lo = 1, hi = 1;
  double base = initial > 0 ? initial : 1;
  for (uint32_t i = 0; i < passes; ++i) {
    double v = energy[i] / base;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (!(hi > lo)) lo = hi - 0.01;
  fprintf(f,
          "<svg class=\"chart\" viewBox=\"0 0 %.0f %.0f\" width=\"%.0f\" height=\"%.0f\" "
          "role=\"img\" aria-label=\"energy per pass\">\n",
          W, H, W, H);
  fputs("<text x=\"4\" y=\"16\" class=\"chart-title\">Energy of the clusters</text>\n", f);
  fprintf(f,
          "<text x=\"4\" y=\"33\" class=\"chart-note\">after each pass, relative to the start: "
          "%.4g at the end</text>\n",
          passes ? energy[passes - 1] / base : 1);
  for (int g = 0; g <= 4; ++g) {
    double y = upper + ph - ph * g / 4.0;
    fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" class=\"grid\"/>\n", left,
            left + pw, y, y);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"end\">%.3f</text>\n",
            left - 4, y + 4, lo + (hi - lo) * g / 4.0);
  }
  fputs("<polyline class=\"line\" points=\"", f);
  for (uint32_t i = 0; i <= passes; ++i)
    fprintf(f, "%.1f,%.1f ", left + (passes ? pw * i / passes : 0),
            upper + ph - ph * ((i ? energy[i - 1] / base : 1) - lo) / (hi - lo));
  fputs("\"/>\n", f);
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"start\">0</text>\n", left,
          upper + ph + 15);
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"end\">%u</text>\n",
          left + pw, upper + ph + 15, passes);
  fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" class=\"axis\" text-anchor=\"middle\">pass</text>\n",
          left + pw / 2, H - 4);
  fputs("</svg>\n", f);
}

/* ---- tables ---- */

static void row(FILE *f, const char *name, const char *format, ...) MCO_PRINTF(3, 4);
static void row(FILE *f, const char *name, const char *format, ...) {
  fputs("<tr><th>", f);
  fputs(name, f);
  fputs("</th><td>", f);
  va_list args;
  va_start(args, format);
  vfprintf(f, format, args);
  va_end(args);
  fputs("</td></tr>\n", f);
}

static const char page_style[] =
    "body{font:15px/1.45 system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;"
    "color:#1d2430;background:#f3f5f8;margin:0}"
    "main{max-width:1380px;margin:0 auto;padding:24px 28px 40px}"
    "h1{font-size:26px;margin:0 0 4px;font-weight:650}"
    "h2{font-size:17px;margin:28px 0 10px;font-weight:600;color:#2b3648}"
    ".sub{color:#5a6577;margin:0 0 8px}"
    ".grid3{display:grid;grid-template-columns:repeat(3,1fr);gap:16px}"
    ".grid2{display:grid;grid-template-columns:1fr 1fr;gap:16px}"
    "figure{margin:0;background:#fff;border:1px solid #dde2ea;border-radius:8px;padding:8px;"
    "text-align:center}"
    "figure img{width:100%;height:auto;display:block}"
    "figcaption{font-size:14px;color:#3c4657;padding:6px 4px 2px}"
    ".card{background:#fff;border:1px solid #dde2ea;border-radius:8px;padding:10px 14px}"
    ".charts{grid-column:span 2;display:grid;grid-template-columns:1fr 1fr;gap:16px;"
    "align-content:start}"
    ".legend-card{margin-top:10px;padding:6px 10px}"
    ".keys{display:flex;flex-wrap:wrap;gap:12px;margin:14px 0 4px}"
    ".key{background:#fff;border:1px solid #dde2ea;border-radius:8px;padding:8px 14px;"
    "font-size:13px;color:#5a6577;min-width:130px}"
    ".key b{display:block;font-size:21px;color:#1d2430;font-weight:650}"
    ".charts svg,.legend{width:100%;height:auto}"
    "svg text{font:12px system-ui,'DejaVu Sans',sans-serif;fill:#3c4657}"
    "svg .chart-title{font-weight:600;font-size:13px;fill:#1d2430}"
    "svg .chart-note{fill:#5a6577}"
    ".bar{fill:#4a7bbf}.grid{stroke:#e4e8ee;stroke-width:1}"
    ".axis-line{stroke:#7a8494;stroke-width:1}"
    ".marker{stroke:#d7191c;stroke-width:1.2;stroke-dasharray:4 3}"
    ".line{fill:none;stroke:#4a7bbf;stroke-width:2}"
    "table{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}"
    "th,td{text-align:left;padding:4px 8px;border-bottom:1px solid #eef1f5;vertical-align:top}"
    "th{font-weight:500;color:#3c4657;width:36%}"
    "td{color:#1d2430}"
    "footer{margin-top:28px;color:#7a8494;font-size:13px}";

typedef struct page {
  const mco_mesh *input, *output;
  const mco_coarsen_report *report;
  const mco_coarsen_options *options;
  const mco_coarsen_json_extras *extras;
  mco_compare_result compare;
  mco_clean_report output_clean; /* the output's components and genus */
  double *face_distance_pct;     /* per output face */
  double *q, *min_angle, *valence;
  size_t valence_count;
  double max_distance_pct;
} page;

static void put_measures(FILE *f, const page *p) {
  const mco_compare_result *c = &p->compare;
  char a[32], b[32];
  fputs("<div class=\"card\"><table>\n", f);
  row(f, "quality Q", "min %.4f, mean %.4f", c->q_min, c->q_mean);
  row(f, "smallest angle", "min %.2f&deg;, mean %.2f&deg;; %.3f%% of triangles below 30&deg;",
      c->min_angle_min, c->min_angle_mean, c->pct_angle_below_30);
  row(f, "valence (interior vertices)", "%.2f%% six, %.2f%% five to seven, of %s",
      c->pct_valence6_interior, c->pct_valence5to7_interior, count_text(a, c->interior_vertices));
  row(f, "Hausdorff distance",
      "%.4f%% of the diagonal (output&rarr;input %.4f%%, input&rarr;output "
      "%.4f%%)",
      c->hausdorff_pct, c->hausdorff_mesh_to_reference_pct, c->hausdorff_reference_to_mesh_pct);
  row(f, "RMS distance", "%.4f%% (%s samples a side and every vertex)", c->rms_pct,
      count_text(a, c->samples_per_side));
  row(f, "self-intersections", "%s", count_text(a, c->self_intersections));
  row(f, "input bounding-box diagonal", "%.6g", c->diagonal);
  const mco_clean_report *in = &p->report->clean, *out = &p->output_clean;
  row(f, "components", "input %s, output %s", count_text(a, in->component_count),
      count_text(b, out->component_count));
  row(f, "genus (sum)", "input %lld, output %lld", (long long)mco_total_genus(in),
      (long long)mco_total_genus(out));
  row(f, "boundary loops", "input %u, output %u", in->result.boundary_loops,
      out->result.boundary_loops);
  fputs("</table></div>\n", f);
}

static void put_run(FILE *f, const page *p) {
  const mco_coarsen_report *r = p->report;
  const mco_coarsen_json_extras *x = p->extras;
  const mco_coarsen_options *o = p->options;
  char a[32], b[32], c[32];
  fputs("<div class=\"card\"><table>\n", f);
  row(f, "n", "%s (the range for this input: %s to %s)", count_text(a, r->n),
      count_text(b, r->n_min), count_text(c, r->n_max));
  row(f, "options",
      "init %s, place %s, relax %u, optimize %u, min-handle %g, adapt %g, sharp %g, faces per "
      "cluster %g, seed %llu",
      mco_coarsen_choice_name("init", (int)o->init),
      mco_coarsen_choice_name("place", (int)o->placement), r->relax_rounds, r->optimize_rounds,
      r->min_handle, r->adapt, r->sharp_angle, r->faces_per_cluster, (unsigned long long)o->seed);
  row(f, "faces clustered", "%s (after %u rounds of refinement)", count_text(a, r->refined_faces),
      r->refine_rounds);
  row(f, "minimisation", "%u pass%s, %s faces moved", r->passes, r->passes == 1 ? "" : "es",
      count_text(a, r->moves));
  row(f, "energy", "initial %.6g, final %.6g (after the repairs %.6g)", r->energy_initial,
      r->energy_final, r->energy_repaired);
  row(f, "repairs", "%u round%s, %s clusters split, %s faces moved", r->repair_rounds,
      r->repair_rounds == 1 ? "" : "s", count_text(a, r->clusters_added),
      count_text(b, r->repair_moves));
  row(f, "collapses back to n", "%s (%u turning a triangle over), %u edge splits, %u angle flips",
      count_text(a, r->collapses), r->collapses_folding, r->edge_splits, r->angle_flips);
  row(f, "optimisation at fixed n", "%u round%s, %s edges flipped", r->optimize_rounds,
      r->optimize_rounds == 1 ? "" : "s", count_text(a, r->optimize_flips));
  row(f, "sharp edges", "%s (%u corners); %u output vertices on corners, %u on sharp edges",
      count_text(a, r->sharp_edges), r->sharp_corners, r->vertices_on_corners,
      r->vertices_on_sharp_edges);
  row(f, "changes of topology",
      "%u holes closed, %u handles cut, %u components dropped (before clustering: %u loops "
      "closed, %u handles cut; on the coarse mesh: %u handles cut, %u necks cut, %u holes closed, "
      "%u opened)",
      r->holes_closed, r->handles_cut, r->components_dropped, r->loops_capped,
      r->handles_cut_before, r->handles_cut_coarse, r->necks_cut, r->holes_closed_coarse,
      r->holes_opened_coarse);
  if (r->change_count) {
    fputs("<tr><th>where</th><td>", f);
    uint32_t shown = r->change_count < 12 ? r->change_count : 12;
    for (uint32_t i = 0; i < shown; ++i) {
      const mco_topology_change *ch = &r->changes[i];
      fprintf(f, "%s%s at (%.4g, %.4g, %.4g)", i ? "<br>" : "", mco_topology_change_name(ch->kind),
              ch->point[0], ch->point[1], ch->point[2]);
    }
    if (shown < r->change_count) fprintf(f, "<br>and %u more", r->change_count - shown);
    fputs("</td></tr>\n", f);
  }
  double stages = mco_coarsen_stage_seconds(r);
  double read = x ? x->seconds_read : 0, write = x ? x->seconds_write : 0;
  double total = x && x->seconds_total > 0 ? x->seconds_total : read + stages + write;
  row(f, "seconds",
      "read %.3f, clean %.3f, refine %.3f, init %.3f, minimise %.3f, repair %.3f, dual %.3f, "
      "collapse %.3f, place %.3f, optimize %.3f, write %.3f; <b>total %.2f</b>",
      read, r->seconds_clean, r->seconds_refine, r->seconds_init, r->seconds_minimise,
      r->seconds_repair, r->seconds_dual, r->seconds_collapse, r->seconds_place,
      r->seconds_optimize, write, total);
  fputs("</table></div>\n", f);
}

/* The document's head, the title and the line under it. */
static void put_title(FILE *f, const page *p, const char *in_name) {
  const mco_coarsen_report *r = p->report;
  const mco_coarsen_json_extras *x = p->extras;
  char a[32], b[32], c[32], d[32];
  fputs(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
      f);
  put_escaped(f, in_name);
  fprintf(f,
          " to %s vertices: meshcoarsen report</title>\n<style>%s</style>\n</head>\n<body>\n"
          "<main>\n<h1>",
          count_text(a, r->n), page_style);
  put_escaped(f, in_name);
  fprintf(f, " &rarr; %s vertices</h1>\n<p class=\"sub\">", count_text(a, r->n));
  fprintf(f, "input %s vertices, %s faces &middot; output %s vertices, %s faces",
          count_text(a, p->input->vertex_count), count_text(b, p->input->face_count),
          count_text(c, p->output->vertex_count), count_text(d, p->output->face_count));
  if (x && x->output_path) {
    fputs(" &middot; written to ", f);
    put_escaped(f, x->output_path);
  }
  fputs("</p>\n", f);
}

/* The key figures in a row: Q, small angles, valence 6, Hausdorff,
   changes of topology, seconds. */
static void put_keys(FILE *f, const page *p) {
  const mco_compare_result *m = &p->compare;
  const mco_coarsen_json_extras *x = p->extras;
  double total = x && x->seconds_total > 0 ? x->seconds_total : 0;
  fputs("<div class=\"keys\">", f);
  fprintf(f, "<div class=\"key\"><b>%.3f</b>mean quality Q</div>", m->q_mean);
  fprintf(f, "<div class=\"key\"><b>%.2f%%</b>triangles with an angle below 30&deg;</div>",
          m->pct_angle_below_30);
  fprintf(f, "<div class=\"key\"><b>%.1f%%</b>interior vertices of valence 6</div>",
          m->pct_valence6_interior);
  fprintf(f, "<div class=\"key\"><b>%.3f%%</b>Hausdorff distance (of the diagonal)</div>",
          m->hausdorff_pct);
  fprintf(f, "<div class=\"key\"><b>%u</b>changes of topology</div>", p->report->change_count);
  if (total > 0) fprintf(f, "<div class=\"key\"><b>%.2f s</b>to coarsen</div>", total);
  fputs("</div>\n", f);
}

/* The input, the clusters and the output side by side in one frame
   (kept in `frame` for the distance picture). */
static mco_result put_pictures(FILE *f, const page *p, double frame[6], mco_error *error) {
  const mco_coarsen_report *r = p->report;
  char a[32], b[32], caption[256];
  const mco_mesh *all[3] = {p->input, &r->clusters, p->output};
  mco_render_tight_frame(all, 3, VIEW_WIDTH, VIEW_HEIGHT, frame);
  fputs("<h2>Input, clusters, output</h2>\n<div class=\"grid3\">\n", f);
  snprintf(caption, sizeof caption, "<b>Input</b>: %s faces", count_text(a, p->input->face_count));
  mco_result res = put_picture(f, p->input, NULL, NULL, frame, "the input", caption, error);
  if (res == MCO_OK) {
    snprintf(caption, sizeof caption, "<b>Clusters</b>: %s on %s faces", count_text(a, r->n),
             count_text(b, r->clusters.face_count));
    res =
        put_picture(f, &r->clusters, r->face_cluster, NULL, frame, "the clusters", caption, error);
  }
  if (res == MCO_OK) {
    snprintf(caption, sizeof caption, "<b>Output</b>: %s vertices, %s faces",
             count_text(a, p->output->vertex_count), count_text(b, p->output->face_count));
    res = put_picture(f, p->output, NULL, NULL, frame, "the output", caption, error);
  }
  fputs("</div>\n", f);
  return res;
}

/* The output coloured by each triangle's distance to the input, and the
   legend of the colours. */
static mco_result put_distance(FILE *f, const page *p, const double frame[6], mco_error *error) {
  uint32_t F = p->output->face_count;
  uint8_t *colours = (uint8_t *)mco_alloc_array(3 * (size_t)F + 1, 1);
  if (!colours) return mco_fail(error, MCO_ERROR_OUT_OF_MEMORY, NULL, 0, -1, "out of memory");
  double top = p->max_distance_pct > 0 ? p->max_distance_pct : 1;
  for (uint32_t face = 0; face < F; ++face)
    ramp_colour(p->face_distance_pct[face] / top, colours + 3 * (size_t)face);
  fputs(
      "<h2>Distance to the input, and the output's triangles</h2>\n<div class=\"grid3\">\n"
      "<div class=\"distance\">\n",
      f);
  char caption[256];
  snprintf(caption, sizeof caption,
           "<b>Output</b>, each triangle coloured by its distance to the input (the largest of "
           "%d points on it; at most %.3g%%)",
           DISTANCE_POINTS, p->max_distance_pct);
  mco_result res = put_picture(f, p->output, NULL, colours, frame,
                               "the output coloured by distance", caption, error);
  free(colours);
  if (res != MCO_OK) return res;
  fputs("<div class=\"card legend-card\">\n", f);
  put_legend(f, top);
  fputs("</div>\n</div>\n", f);
  return MCO_OK;
}

/* The histograms of the smallest angles, of Q and of the valences, and the
   energy per pass. */
static void put_charts(FILE *f, const page *p) {
  const mco_coarsen_report *r = p->report;
  uint32_t F = p->output->face_count;
  fputs("<div class=\"charts\">\n<div class=\"card\">\n", f);
  const histogram angles = {.title = "Smallest angle of each triangle",
                            .unit = "\xc2\xb0",
                            .what = "triangles",
                            .axis = "degrees (30 dashed)",
                            .tick_format = "%.0f",
                            .lo = 0,
                            .hi = 60,
                            .tick = 10,
                            .marker = 30,
                            .bins = 30};
  put_histogram(f, &angles, p->min_angle, F);
  fputs("</div>\n<div class=\"card\">\n", f);
  const histogram quality = {.title = "Quality Q of each triangle",
                             .unit = "",
                             .what = "triangles",
                             .axis =
                                 "Q = 6/\xe2\x88\x9a"
                                 "3 A/(p h)",
                             .tick_format = "%.1f",
                             .lo = 0,
                             .hi = 1,
                             .tick = 0.2,
                             .marker = -1,
                             .bins = 25};
  put_histogram(f, &quality, p->q, F);
  fputs("</div>\n<div class=\"card\">\n", f);
  double vmax = 10;
  for (size_t i = 0; i < p->valence_count; ++i)
    if (p->valence[i] > vmax) vmax = p->valence[i];
  if (vmax > 40) vmax = 40;
  const histogram valences = {.title = "Valence of interior vertices",
                              .unit = "",
                              .what = "vertices",
                              .axis = "edges at the vertex",
                              .tick_format = "%.0f",
                              .lo = 3,
                              .hi = vmax + 1,
                              .tick = 1,
                              .marker = -1,
                              .bins = (int)(vmax + 1 - 3),
                              .integer = 1};
  put_histogram(f, &valences, p->valence, p->valence_count);
  fputs("</div>\n<div class=\"card\">\n", f);
  put_energy(f, r->energy_initial, r->energy_per_pass, r->passes);
  fputs("</div>\n</div>\n", f);
}

/* The page: title and key figures, the pictures, the distance picture
   beside the charts, compare's measures and the run's figures. */
static mco_result put_page(FILE *f, page *p, mco_error *error) {
  const mco_coarsen_json_extras *x = p->extras;
  const char *in_name = base_name(x ? x->input_path : NULL);
  put_title(f, p, in_name);
  put_keys(f, p);
  double frame[6];
  mco_result res = put_pictures(f, p, frame, error);
  if (res != MCO_OK) return res;
  res = put_distance(f, p, frame, error);
  if (res != MCO_OK) return res;
  put_charts(f, p);
  fputs("</div>\n", f);
  fputs("<div class=\"grid2\">\n<div>\n<h2>Measures (meshcoarsen compare)</h2>\n", f);
  put_measures(f, p);
  fputs("</div>\n<div>\n<h2>The run</h2>\n", f);
  put_run(f, p);
  fputs("</div>\n</div>\n<footer>Made by meshcoarsen " MCO_VERSION_STRING " from ", f);
  put_escaped(f, x && x->input_path ? x->input_path : in_name);
  fputs(".</footer>\n</main>\n</body>\n</html>\n", f);
  return MCO_OK;
}

/* Each output face's distance to the input in % of the diagonal: the
   largest over its centroid, edge midpoints and the points halfway from the
   centroid to the corners. */
static mco_result face_distances(page *p) {
  const mco_mesh *m = p->output;
  size_t F = m->face_count;
  double *points = (double *)mco_alloc_array(3 * DISTANCE_POINTS * F + 1, sizeof(double));
  double *d = (double *)mco_alloc_array(DISTANCE_POINTS * F + 1, sizeof(double));
  p->face_distance_pct = (double *)mco_alloc_array(F + 1, sizeof(double));
  if (!points || !d || !p->face_distance_pct) {
    free(points);
    free(d);
    return MCO_ERROR_OUT_OF_MEMORY;
  }
  static const double w[DISTANCE_POINTS][3] = {{1 / 3.0, 1 / 3.0, 1 / 3.0},
                                               {0.5, 0.5, 0},
                                               {0, 0.5, 0.5},
                                               {0.5, 0, 0.5},
                                               {4 / 6.0, 1 / 6.0, 1 / 6.0},
                                               {1 / 6.0, 4 / 6.0, 1 / 6.0},
                                               {1 / 6.0, 1 / 6.0, 4 / 6.0}};
  for (size_t f = 0; f < F; ++f) {
    const uint32_t *t = m->indices + 3 * f;
    for (int s = 0; s < DISTANCE_POINTS; ++s)
      for (int k = 0; k < 3; ++k)
        points[3 * (DISTANCE_POINTS * f + (size_t)s) + (size_t)k] =
            w[s][0] * m->positions[3 * (size_t)t[0] + (size_t)k] +
            w[s][1] * m->positions[3 * (size_t)t[1] + (size_t)k] +
            w[s][2] * m->positions[3 * (size_t)t[2] + (size_t)k];
  }
  mco_result r = mco_point_distances(p->input, points, DISTANCE_POINTS * F, d);
  if (r == MCO_OK) {
    double scale = p->compare.diagonal > 0 ? 100 / p->compare.diagonal : 0;
    p->max_distance_pct = 0;
    for (size_t f = 0; f < F; ++f) {
      double worst = 0;
      for (int s = 0; s < DISTANCE_POINTS; ++s)
        if (d[DISTANCE_POINTS * f + (size_t)s] > worst) worst = d[DISTANCE_POINTS * f + (size_t)s];
      p->face_distance_pct[f] = worst * scale;
      if (worst * scale > p->max_distance_pct) p->max_distance_pct = worst * scale;
    }
  }
  free(points);
  free(d);
  return r;
}

/* The output's per-triangle quality and its interior vertices' valences. */
static mco_result output_quality(page *p) {
  const mco_mesh *m = p->output;
  uint32_t *valence = (uint32_t *)mco_alloc_array((size_t)m->vertex_count + 1, sizeof(uint32_t));
  p->q = (double *)mco_alloc_array((size_t)m->face_count + 1, sizeof(double));
  p->min_angle = (double *)mco_alloc_array((size_t)m->face_count + 1, sizeof(double));
  p->valence = (double *)mco_alloc_array((size_t)m->vertex_count + 1, sizeof(double));
  mco_result r = valence && p->q && p->min_angle && p->valence ? MCO_OK : MCO_ERROR_OUT_OF_MEMORY;
  if (r == MCO_OK) r = mco_mesh_quality(m, p->q, p->min_angle, valence);
  if (r == MCO_OK) {
    p->valence_count = 0;
    for (uint32_t v = 0; v < m->vertex_count; ++v)
      if (valence[v]) p->valence[p->valence_count++] = valence[v];
  }
  free(valence);
  return r;
}

mco_result mco_write_report_html(const char *path, const mco_mesh *input, const mco_mesh *output,
                                 const mco_coarsen_report *report,
                                 const mco_coarsen_options *options,
                                 const mco_coarsen_json_extras *extras, mco_error *error) {
  mco_error_clear(error, path);
  if (!path || !input || !output || !report || !options)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1,
                    "report: no path, input, output, report or options");
  if (!report->face_cluster || !report->clusters.face_count)
    return mco_fail(error, MCO_ERROR_INVALID_ARGUMENT, path, 0, -1,
                    "report: the coarsening kept no clusters (options.keep_clusters)");
  page p;
  memset(&p, 0, sizeof p);
  p.input = input;
  p.output = output;
  p.report = report;
  p.options = options;
  p.extras = extras;
  mco_mesh cleaned;
  memset(&cleaned, 0, sizeof cleaned);
  mco_result r =
      mco_compare(input, output, MCO_DEFAULT_COMPARE_SAMPLES, MCO_DEFAULT_COMPARE_SEED, &p.compare);
  if (r == MCO_OK) r = mco_clean(output, NULL, &cleaned, &p.output_clean);
  mco_mesh_free(&cleaned);
  if (r == MCO_OK) r = face_distances(&p);
  if (r == MCO_OK) r = output_quality(&p);
  char *text = NULL;
  size_t size = 0;
  if (r == MCO_OK) {
    FILE *f = open_memstream(&text, &size);
    if (!f) {
      r = MCO_ERROR_OUT_OF_MEMORY;
    } else {
      r = put_page(f, &p, error);
      if (ferror(f) && r == MCO_OK) r = MCO_ERROR_OUT_OF_MEMORY;
      if (fclose(f) != 0 && r == MCO_OK) r = MCO_ERROR_OUT_OF_MEMORY;
    }
  }
  if (r == MCO_OK) {
    r = mco_write_bytes_atomically(path, text, size, error);
  } else if (error && error->code == MCO_OK) {
    mco_fail(error, r, path, 0, -1, "report: %s", mco_result_string(r));
  }
  if (r != MCO_OK && error) snprintf(error->file, sizeof error->file, "%s", path);
  free(text);
  free(p.face_distance_pct);
  free(p.q);
  free(p.min_angle);
  free(p.valence);
  mco_clean_report_free(&p.output_clean);
  return r;
}
