cmake_minimum_required(VERSION 3.16)
project(meshcoarsen VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

option(MCO_WERROR "Treat warnings as errors" OFF)
option(MCO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCO_TSAN "Build with ThreadSanitizer (clang; the thread test: scripts/test.sh)" OFF)
option(MCO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MCO_CHECK_INCREMENTAL "Check every incremental check of the repairs against a full one (tests)" OFF)
option(MCO_BENCH "Build the benchmark programs (needs libassimp-dev, libmeshoptimizer-dev, libcgal-dev)" OFF)
# the tests only where this is the project built, not one used by another
# (add_subdirectory, FetchContent: the libraries and their aliases only)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MCO_TOP_LEVEL ON)
else()
  set(MCO_TOP_LEVEL OFF)
endif()
option(MCO_TESTS "Build the tests" ${MCO_TOP_LEVEL})
if(MCO_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# where scripts/meshes.py assembles the real meshes (DIR/meshes/) for the tests and benchmarks
set(MCO_DATA_DIR "${CMAKE_BINARY_DIR}/data" CACHE PATH "The folder of the real meshes (meshes/)")

include(GNUInstallDirs)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

if(MCO_CHECK_INCREMENTAL)
  add_compile_definitions(MCO_CHECK_INCREMENTAL)
endif()

# the same bytes from gcc and clang: arithmetic as written, no fused
# multiply-add contraction (and no fast-math anywhere)
add_compile_options(-ffp-contract=off)

set(MCO_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla)
if(MCO_WERROR)
  list(APPEND MCO_WARNINGS -Werror)
endif()
if(MCO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MCO_TSAN)
  if(MCO_SANITIZE)
    message(FATAL_ERROR "MCO_TSAN and MCO_SANITIZE exclude each other")
  endif()
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()

# the library, folder by folder from the foundations up (README, Source layout)
set(MCO_SOURCES
  src/common/error.c src/common/alloc.c src/common/heap.c src/common/sort.c
  src/common/union_find.c src/common/parallel.c src/common/geometry.c src/common/builder.c
  src/common/clock.c src/common/palette.c src/common/pair_table.c
  src/io/text.c src/io/output.c src/io/ply.c src/io/obj.c src/io/off.c
  src/io/stl.c src/io/file.c
  src/mesh/incidence.c src/mesh/weld.c src/mesh/stats.c src/mesh/topology.c src/mesh/clean.c
  src/mesh/scale.c src/mesh/demo.c src/mesh/bvh.c
  src/coarsen/changes.c src/coarsen/budget.c src/coarsen/init.c src/coarsen/minimise.c
  src/coarsen/split.c src/coarsen/surgery.c src/coarsen/refine.c
  src/coarsen/features.c src/coarsen/density.c src/coarsen/dual.c src/coarsen/place.c
  src/coarsen/checks.c src/coarsen/repair.c src/coarsen/collapse.c src/coarsen/optimize.c src/coarsen/pairs.c src/coarsen/coarsen.c
  src/coarsen/options.c
  src/measure/compare.c
  src/report/json.c src/report/json_reports.c src/report/render.c src/report/html_report.c)

# one set of objects, built position-independent, for both libraries
add_library(mco_objects OBJECT ${MCO_SOURCES})
set_target_properties(mco_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(mco_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(mco_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(mco_objects PRIVATE ${MCO_WARNINGS})
target_link_libraries(mco_objects PUBLIC ZLIB::ZLIB Threads::Threads m)

add_library(meshcoarsen_static STATIC $<TARGET_OBJECTS:mco_objects>)
set_target_properties(meshcoarsen_static PROPERTIES OUTPUT_NAME meshcoarsen)
target_include_directories(meshcoarsen_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(meshcoarsen_static PUBLIC ZLIB::ZLIB Threads::Threads m)

add_library(meshcoarsen_shared SHARED $<TARGET_OBJECTS:mco_objects>)
set_target_properties(meshcoarsen_shared PROPERTIES OUTPUT_NAME meshcoarsen
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(meshcoarsen_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(meshcoarsen_shared PUBLIC ZLIB::ZLIB Threads::Threads m)

# the names another project links: meshcoarsen::static, meshcoarsen::shared,
# and meshcoarsen::meshcoarsen (here the static library unless
# BUILD_SHARED_LIBS; in the installed package the shared one unless
# meshcoarsen_STATIC, cmake/meshcoarsenConfig.cmake.in)
set_target_properties(meshcoarsen_static PROPERTIES EXPORT_NAME static)
set_target_properties(meshcoarsen_shared PROPERTIES EXPORT_NAME shared)
add_library(meshcoarsen::static ALIAS meshcoarsen_static)
add_library(meshcoarsen::shared ALIAS meshcoarsen_shared)
if(BUILD_SHARED_LIBS)
  add_library(meshcoarsen::meshcoarsen ALIAS meshcoarsen_shared)
else()
  add_library(meshcoarsen::meshcoarsen ALIAS meshcoarsen_static)
endif()

# the program uses the public header only
add_executable(meshcoarsen cli/main.c)
target_compile_options(meshcoarsen PRIVATE ${MCO_WARNINGS})
target_link_libraries(meshcoarsen PRIVATE meshcoarsen_static)

if(MCO_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MCO_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MCO_BENCH)
  add_subdirectory(bench)
endif()

install(FILES include/meshcoarsen.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS meshcoarsen_static meshcoarsen_shared EXPORT meshcoarsenTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS meshcoarsen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# CMake's package: find_package(meshcoarsen CONFIG) finds it under the prefix
set(MCO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/meshcoarsen)
install(EXPORT meshcoarsenTargets NAMESPACE meshcoarsen:: DESTINATION ${MCO_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/meshcoarsenConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/meshcoarsenConfig.cmake INSTALL_DESTINATION ${MCO_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/meshcoarsenConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshcoarsenConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/meshcoarsenConfigVersion.cmake DESTINATION ${MCO_CMAKE_DIR})
# the pkg-config file finds the prefix relative to itself, so the install can move
file(RELATIVE_PATH MCO_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(meshcoarsen.pc.in meshcoarsen.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meshcoarsen.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT AND MCO_TOP_LEVEL)
  file(GLOB_RECURSE MCO_FORMAT_FILES ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.[ch]
    ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.[ch]
    ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.[ch] ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.[ch]
    ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.[ch] ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_custom_target(format COMMAND ${CLANG_FORMAT} -i ${MCO_FORMAT_FILES})
endif()
