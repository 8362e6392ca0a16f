// A C++ program of another project that uses meshcoarsen through CMake
// (tests/cmake_consumer, tests/install_test.sh): the header compiled as C++
// with every warning an error, a mesh held in std::vector and coarsened to
// exactly 100 vertices, the library's error for an n out of range.
#include <meshcoarsen.h>

#include <cstdio>
#include <vector>

int main() {
  mco_mesh demo{};
  mco_demo_options options{24, 1};
  if (mco_demo_mesh(&options, &demo) != MCO_OK) return 1;
  // the caller's arrays, as a C++ program holds them
  std::vector<double> positions(demo.positions,
                                demo.positions + 3 * std::size_t(demo.vertex_count));
  std::vector<uint32_t> indices(demo.indices, demo.indices + 3 * std::size_t(demo.face_count));
  mco_mesh_free(&demo);
  mco_mesh input{};
  input.vertex_count = uint32_t(positions.size() / 3);
  input.face_count = uint32_t(indices.size() / 3);
  input.positions = positions.data();
  input.indices = indices.data();

  mco_coarsen_options coarsen{};
  coarsen.n = 100;
  mco_mesh output{};
  mco_coarsen_report report{};
  if (mco_coarsen(&input, &coarsen, &output, &report) != MCO_OK || output.vertex_count != 100) {
    std::fprintf(stderr, "coarsen to 100 did not give 100 vertices\n");
    return 1;
  }
  std::printf("C++: %u faces to %u vertices, %u faces\n", input.face_count, output.vertex_count,
              output.face_count);
  mco_mesh_free(&output);
  mco_coarsen_report_free(&report);

  coarsen.n = 2;
  mco_result refused = mco_coarsen(&input, &coarsen, &output, &report);
  bool range = refused == MCO_ERROR_RANGE && report.n_min == 4 && output.positions == nullptr;
  mco_coarsen_report_free(&report);
  if (!range) std::fprintf(stderr, "n = 2: %s, not MCO_ERROR_RANGE\n", mco_result_name(refused));
  return range ? 0 : 1;
}
