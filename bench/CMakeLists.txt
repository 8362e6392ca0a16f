# Benchmarks (built with -DMCO_BENCH=ON; needs libassimp-dev, libmeshoptimizer-dev,
# libcgal-dev and a C++ compiler):
# - bench_io: read, stats and clean+topology throughput and peak memory of the
#   library beside Assimp's ReadFile, in one run (bench_io.c, assimp_import.cpp).
#   Target `bench` runs it on the default meshes from MCO_DATA_DIR.
# - bench_info.sh: whole-process time and peak memory of `meshcoarsen info`
#   beside `assimp info` (target `bench_info`, needs assimp-utils).
# - bench_coarsen.sh: the coarsening beside meshoptimizer (meshopt_driver).
# - bench_peers.sh: the coarsening's output quality beside CGAL's isotropic
#   remeshing (cgal_remesh, needs libcgal-dev) and meshoptimizer (target
#   `bench_peers`).
enable_language(CXX)

find_package(assimp CONFIG QUIET)
if(TARGET assimp::assimp)
  set(MCO_BENCH_ASSIMP assimp::assimp)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
  set(MCO_BENCH_ASSIMP PkgConfig::ASSIMP)
endif()

add_executable(bench_io bench_io.c assimp_import.cpp)
set_target_properties(bench_io PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
target_include_directories(bench_io PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_io PRIVATE
  MCO_DATA_DIR="${MCO_DATA_DIR}"
  MCO_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_compile_options(bench_io PRIVATE
  $<$<COMPILE_LANGUAGE:C>:${MCO_WARNINGS}>
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
target_link_libraries(bench_io PRIVATE meshcoarsen_static ${MCO_BENCH_ASSIMP} ZLIB::ZLIB)

add_custom_target(bench
  COMMAND bench_io
  DEPENDS bench_io
  USES_TERMINAL
  COMMENT "bench_io on the default meshes")
add_custom_target(bench_info
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_info.sh ${CMAKE_BINARY_DIR}
  DEPENDS meshcoarsen
  USES_TERMINAL
  COMMENT "bench_info.sh: meshcoarsen info vs assimp info")

# meshopt_driver: meshoptimizer's meshopt_simplify, the coarsening benchmark's
# peer (Debian's libmeshoptimizer-dev; linked as C++).
find_library(MCO_MESHOPT_LIBRARY meshoptimizer REQUIRED)
add_executable(meshopt_driver meshopt_driver.c)
target_compile_options(meshopt_driver PRIVATE ${MCO_WARNINGS})
target_link_libraries(meshopt_driver PRIVATE meshcoarsen_static ${MCO_MESHOPT_LIBRARY} ZLIB::ZLIB m)
set_target_properties(meshopt_driver PROPERTIES LINKER_LANGUAGE CXX)

# cgal_remesh: CGAL's Polygon_mesh_processing::isotropic_remeshing aimed at n
# vertices, a peer of bench_peers.sh (Debian's libcgal-dev, header-only).
find_package(CGAL REQUIRED)
add_executable(cgal_remesh cgal_remesh.cpp)
set_target_properties(cgal_remesh PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
set(MCO_CXX_WARNINGS -Wall -Wextra)
if(MCO_WERROR)
  list(APPEND MCO_CXX_WARNINGS -Werror)
endif()
target_compile_options(cgal_remesh PRIVATE ${MCO_CXX_WARNINGS} -O2)
target_link_libraries(cgal_remesh PRIVATE meshcoarsen_static CGAL::CGAL ZLIB::ZLIB)

add_custom_target(bench_peers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_peers.sh ${CMAKE_BINARY_DIR}
  DEPENDS meshcoarsen meshopt_driver cgal_remesh
  USES_TERMINAL
  COMMENT "bench_peers.sh: meshcoarsen beside CGAL's isotropic remeshing and meshopt_simplify")
