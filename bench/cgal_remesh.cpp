/*
 * cgal_remesh: a peer of the coarsening in bench_peers.sh. Reads a mesh
 * (meshcoarsen's reader: PLY, OBJ, OFF, STL), cleans it with mco_clean (welds
 * identical positions, drops degenerate and duplicate faces, orients, splits
 * non-manifold edges and vertices), builds a CGAL::Surface_mesh (kernel
 * Exact_predicates_inexact_constructions_kernel) and runs CGAL's
 * Polygon_mesh_processing::isotropic_remeshing on all of it: 5 iterations,
 * the border edges in the edge_is_constrained_map (never flipped, their
 * vertices never moved; split and collapsed along the border), no feature
 * edges. The target edge length starts at L = sqrt(2 A / (sqrt(3) N)), the
 * edge of an equilateral mesh of area A with N vertices; each further remesh
 * starts again from the input with L *= sqrt(V / N) (V the vertex count of
 * the last one) or, once two remeshes are known, the secant step in
 * log L, log V. At most 4 remeshes; the one whose vertex count is closest to
 * N is kept and written as a binary PLY (meshcoarsen's writer: to a temporary
 * file renamed into place).
 *
 *   cgal_remesh IN OUT N
 *
 * Prints on stdout one line: the vertex count, the edge length, the remeshes
 * done, the seconds of the kept remesh and of all of them. Exit status 0 on
 * success, 1 on a failure (message on stderr), 2 on usage.
 */
#include "meshcoarsen.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Kernel;
typedef CGAL::Surface_mesh<Kernel::Point_3> Mesh;
typedef Mesh::Vertex_index Vertex;
typedef Mesh::Edge_index Edge;
namespace PMP = CGAL::Polygon_mesh_processing;

void report(const char *what, const mco_error *error) {
  char text[1200];
  mco_error_format(error, text, sizeof text);
  std::fprintf(stderr, "cgal_remesh: %s: %s\n", what, text);
}

/* The cleaned mesh as a Surface_mesh; false (and a message) when a face
   cannot be added. */
bool build(const mco_mesh &in, Mesh &mesh) {
  std::vector<Vertex> vertex(in.vertex_count);
  for (uint32_t v = 0; v < in.vertex_count; ++v) {
    const double *p = in.positions + 3 * (size_t)v;
    vertex[v] = mesh.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
  }
  for (uint32_t f = 0; f < in.face_count; ++f) {
    const uint32_t *t = in.indices + 3 * (size_t)f;
    if (mesh.add_face(vertex[t[0]], vertex[t[1]], vertex[t[2]]) == Mesh::null_face()) {
      std::fprintf(stderr, "cgal_remesh: face %u (%u %u %u) cannot be added to the Surface_mesh\n",
                   f, t[0], t[1], t[2]);
      return false;
    }
  }
  if (!CGAL::is_valid_polygon_mesh(mesh) || !CGAL::is_triangle_mesh(mesh)) {
    std::fprintf(stderr, "cgal_remesh: the cleaned mesh is not a valid triangle Surface_mesh\n");
    return false;
  }
  return true;
}

/* One remesh of a copy of `input` with edge length L. */
void remesh(const Mesh &input, double L, Mesh &out) {
  out = input;
  Mesh::Property_map<Edge, bool> constrained =
      out.add_property_map<Edge, bool>("e:mco_constrained", false).first;
  for (Edge e : out.edges())
    if (out.is_border(e)) constrained[e] = true;
  PMP::isotropic_remeshing(faces(out), L, out,
                           CGAL::parameters::number_of_iterations(5)
                               .edge_is_constrained_map(constrained)
                               .protect_constraints(false));
  out.remove_property_map(constrained);
  out.collect_garbage();
}

bool write(const char *path, const Mesh &mesh) {
  mco_mesh out;
  if (mco_mesh_alloc(&out, (uint32_t)mesh.number_of_vertices(), (uint32_t)mesh.number_of_faces()) !=
      MCO_OK) {
    std::fprintf(stderr, "cgal_remesh: out of memory\n");
    return false;
  }
  for (Vertex v : mesh.vertices()) {
    const Kernel::Point_3 &p = mesh.point(v);
    for (int k = 0; k < 3; ++k) out.positions[3 * (size_t)(uint32_t)v + k] = p[k];
  }
  size_t i = 0;
  for (Mesh::Face_index f : mesh.faces())
    for (Vertex v : mesh.vertices_around_face(mesh.halfedge(f))) out.indices[i++] = (uint32_t)v;
  mco_error error;
  mco_result r = mco_write(path, &out, NULL, &error);
  mco_mesh_free(&out);
  if (r != MCO_OK) {
    report("cannot write", &error);
    return false;
  }
  return true;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const char *in_path, const char *out_path, unsigned long n) {
  auto t_all = std::chrono::steady_clock::now();
  mco_mesh in;
  mco_error error;
  if (mco_read(in_path, &in, &error) != MCO_OK) {
    report("cannot read", &error);
    return 1;
  }
  mco_clean_report clean;
  if (mco_clean_in_place(&in, NULL, &clean) != MCO_OK) {
    std::fprintf(stderr, "cgal_remesh: %s: clean-up failed (no face left?)\n", in_path);
    mco_mesh_free(&in);
    return 1;
  }
  mco_clean_report_free(&clean);
  Mesh input;
  bool built = build(in, input);
  mco_mesh_free(&in);
  if (!built) return 1;
  size_t degenerate = 0;
  for (Mesh::Face_index f : input.faces())
    if (PMP::is_degenerate_triangle_face(f, input)) ++degenerate;
  if (degenerate)
    std::fprintf(stderr, "cgal_remesh: note: %zu degenerate faces in the cleaned input\n",
                 degenerate);
  double area = PMP::area(input);
  if (!(area > 0) || !std::isfinite(area)) {
    std::fprintf(stderr, "cgal_remesh: the mesh has no area\n");
    return 1;
  }

  double L = std::sqrt(2 * area / (std::sqrt(3.0) * (double)n));
  double best_L = 0, best_seconds = 0, prev_L = 0, prev_V = 0;
  long best_diff = -1;
  int done = 0;
  Mesh best, out;
  for (int step = 0; step < 4; ++step) {
    auto t0 = std::chrono::steady_clock::now();
    remesh(input, L, out);
    double s = seconds_since(t0);
    ++done;
    double V = (double)out.number_of_vertices();
    long diff = std::labs((long)out.number_of_vertices() - (long)n);
    std::fprintf(stderr, "cgal_remesh: L %.6g: %zu vertices (%.2f s)\n", L,
                 (size_t)out.number_of_vertices(), s);
    if (best_diff < 0 || diff < best_diff) {
      best_diff = diff, best_L = L, best_seconds = s;
      std::swap(best, out);
    }
    if (diff == 0 || !(V > 0)) break;
    double next = L * std::sqrt(V / (double)n);
    if (prev_V > 0 && V != prev_V) {
      /* V ~ c L^k: the exponent from the last two remeshes, kept near -2 */
      double k = std::log(V / prev_V) / std::log(L / prev_L);
      if (std::isfinite(k) && k < -1 && k > -4) next = L * std::pow((double)n / V, 1 / k);
    }
    prev_L = L, prev_V = V, L = next;
  }
  if (!write(out_path, best)) return 1;
  std::printf(
      "cgal_remesh: %zu vertices (asked %lu), edge length %.6g, %d remeshes, %.3f s for the "
      "kept one, %.3f s in all\n",
      (size_t)best.number_of_vertices(), n, best_L, done, best_seconds, seconds_since(t_all));
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cgal_remesh IN OUT N\n");
    return 2;
  }
  char *end = NULL;
  unsigned long n = std::strtoul(argv[3], &end, 10);
  if (!end || *end || n < 4 || n > 0x2aaaaaaaul) {
    std::fprintf(stderr, "cgal_remesh: N must be a whole number of at least 4\n");
    return 2;
  }
  try {
    return run(argv[1], argv[2], n);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "cgal_remesh: CGAL failed: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "cgal_remesh: CGAL failed (an exception)\n");
  }
  return 1;
}
