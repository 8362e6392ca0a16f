# Tests: unit tests on tiny meshes (C), property tests on the real meshes of
# data/meshes (assembled in MCO_DATA_DIR by the fixture `meshes`, which
# fetches the dragon), CLI tests (Python, standard library only), the report
# page (Python with NumPy, headless Chromium), the bad-input corpus and the
# fuzz corpus replay.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# the unit tests call the library's private stages through their folders' headers
include_directories(${CMAKE_SOURCE_DIR}/src)
# Debian's python3, with NumPy: the report's and the Python package's tests
set(MCO_PYTHON /usr/bin/python3 CACHE FILEPATH "The interpreter of the tests that need NumPy")

add_test(NAME meshes COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/meshes.py
         ${MCO_DATA_DIR} --program $<TARGET_FILE:meshcoarsen>)
set_tests_properties(meshes PROPERTIES FIXTURES_SETUP meshes TIMEOUT 600)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/fuzz/replay.cmake)
  include(${CMAKE_SOURCE_DIR}/fuzz/replay.cmake)
endif()

# unit tests on tiny meshes, one program per module of src/ (tests/test_<module>.c),
# with the small meshes they share (fixtures.c)
add_library(mco_test_fixtures STATIC fixtures.c)
target_link_libraries(mco_test_fixtures PUBLIC meshcoarsen_static)
target_compile_options(mco_test_fixtures PRIVATE ${MCO_WARNINGS})
set(MCO_UNIT_TESTS
  sort pair_table geometry heap union_find          # common/
  text ply obj off stl file                         # io/
  stats weld topology clean demo                    # mesh/
  budget split density features place collapse     # coarsen/ (the stages, on small meshes)
  optimize repair options
  compare                                           # measure/
  json_reports render html_report)                  # report/
foreach(module ${MCO_UNIT_TESTS})
  add_executable(test_${module} test_${module}.c)
  target_link_libraries(test_${module} PRIVATE mco_test_fixtures)
  target_compile_options(test_${module} PRIVATE ${MCO_WARNINGS})
  add_test(NAME ${module} COMMAND test_${module})
  set_tests_properties(${module} PROPERTIES TIMEOUT 60) # a stage that loops fails fast
endforeach()

add_executable(test_meshes test_meshes.c)
target_link_libraries(test_meshes PRIVATE mco_test_fixtures)
target_compile_options(test_meshes PRIVATE ${MCO_WARNINGS})
add_test(NAME real_meshes COMMAND test_meshes ${MCO_DATA_DIR})
set_tests_properties(real_meshes PROPERTIES TIMEOUT 1800)
add_test(NAME manifest COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/manifest_check.py
         $<TARGET_FILE:meshcoarsen> ${MCO_DATA_DIR})

# the layout's rules: one-way includes between src/'s folders, sizes
add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py
         ${CMAKE_SOURCE_DIR})

add_test(NAME cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py
         $<TARGET_FILE:meshcoarsen> ${MCO_DATA_DIR})

# the --report page opened in headless Chromium (Debian's chromium:
# scripts/setup.sh), its pictures decoded with NumPy; and render --clusters
add_test(NAME report COMMAND ${MCO_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py
         $<TARGET_FILE:meshcoarsen> ${MCO_DATA_DIR})
set_tests_properties(report PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED meshes RESOURCE_LOCK chromium)

add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
if(MCO_SANITIZE)
  # a program linking the sanitized library needs the sanitizers' runtimes too
  set_tests_properties(install PROPERTIES ENVIRONMENT "MCO_TEST_CFLAGS=-fsanitize=address,undefined")
elseif(MCO_TSAN)
  set_tests_properties(install PROPERTIES ENVIRONMENT "MCO_TEST_CFLAGS=-fsanitize=thread")
endif()

# the Python package as pip builds it, in fresh virtual environments (not
# again under the sanitizers: the package is built apart from this build)
if(NOT MCO_SANITIZE AND NOT MCO_TSAN)
  add_test(NAME pip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${CMAKE_BINARY_DIR}
           ${MCO_DATA_DIR})
  set_tests_properties(pip PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED meshes LABELS python)
endif()

# the Blender add-on in Debian's Blender (background mode), with the build's
# staged package (not again under the sanitizers: Blender loads the package)
if(NOT MCO_SANITIZE AND NOT MCO_TSAN)
  add_test(NAME blender COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender_test.sh)
  set_tests_properties(blender PROPERTIES TIMEOUT 600 LABELS blender ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()

# the npm package (WebAssembly, built with emscripten apart from this build)
# from Node, its declarations through tsc, and its page in headless Chromium
if(NOT MCO_SANITIZE AND NOT MCO_TSAN)
  add_test(NAME web COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web_test.sh ${CMAKE_BINARY_DIR}
           ${MCO_DATA_DIR})
  # one Chromium at a time (with the report's test): a loaded machine draws late
  set_tests_properties(web PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED meshes LABELS web
    RESOURCE_LOCK chromium)
endif()

# the stages on real meshes (DATA_DIR/meshes)
foreach(module refine init minimise dual)
  add_executable(test_${module} test_${module}.c)
  target_link_libraries(test_${module} PRIVATE mco_test_fixtures)
  target_compile_options(test_${module} PRIVATE ${MCO_WARNINGS})
  add_test(NAME ${module} COMMAND test_${module} ${MCO_DATA_DIR})
  set_tests_properties(${module} PROPERTIES FIXTURES_REQUIRED meshes)
endforeach()

# the coarsening as a whole, the output vertex of each input face, damaged
# meshes the fuzzer found at every n, and every allocation of the
# coarsening failed in turn
foreach(module coarsen face_vertex damaged out_of_memory)
  add_executable(test_${module} test_${module}.c)
  target_link_libraries(test_${module} PRIVATE mco_test_fixtures)
  target_compile_options(test_${module} PRIVATE ${MCO_WARNINGS})
  add_test(NAME ${module} COMMAND test_${module} ${MCO_DATA_DIR})
endforeach()

# four threads at once on four real meshes, against the same calls made
# one after the other (also under ThreadSanitizer: MCO_TSAN, scripts/test.sh)
add_executable(test_threads test_threads.c)
target_link_libraries(test_threads PRIVATE mco_test_fixtures)
target_compile_options(test_threads PRIVATE ${MCO_WARNINGS})
add_test(NAME threads COMMAND test_threads ${MCO_DATA_DIR})
set_tests_properties(threads PROPERTIES TIMEOUT 900)
set_tests_properties(real_meshes manifest cli coarsen face_vertex out_of_memory threads
                     PROPERTIES FIXTURES_REQUIRED meshes)
add_executable(test_sweep test_sweep.c)
target_link_libraries(test_sweep PRIVATE mco_test_fixtures)
target_compile_options(test_sweep PRIVATE ${MCO_WARNINGS})
# the sweep of every mesh at its minimum, 1%, 5%, 20%, 200, 1000 and 3000
# vertices, one test per mesh so that they run in parallel
foreach(mesh armadillo_26k blobby_3cc bunny bunny_lowpoly cheese dragon eight elephant_holes
        fandisk hinge_cad igea nefertiti ogre pig_stl rotor spider_dirty suzanne_lowpoly
        asterion_bed_cad gmax_bed_cad hex_nut_cad koonovo_bed_cad sl1_bed_cad
        bicycle_thin ford_focus_artist piano_artist pine_leaves table_football_dirty teddy_artist
        wheelchair_dirty demo)
  add_test(NAME sweep_${mesh} COMMAND test_sweep ${MCO_DATA_DIR} ${mesh})
  set_tests_properties(sweep_${mesh} PROPERTIES LABELS slow FIXTURES_REQUIRED meshes)
endforeach()

# The Python package (python/), staged in the build tree over the build's
# shared library, tested with pytest by Debian's python3 (python3-cffi,
# python3-numpy, python3-pytest, python3-meshio: scripts/setup.sh). Not
# under the sanitizers: their library cannot be loaded into an
# uninstrumented interpreter.
if(NOT MCO_SANITIZE AND NOT MCO_TSAN)
  add_custom_target(python_package ALL
    COMMAND ${MCO_PYTHON} ${CMAKE_SOURCE_DIR}/python/stage.py ${CMAKE_BINARY_DIR}/python
            $<TARGET_FILE:meshcoarsen_shared> ${CMAKE_SOURCE_DIR}/include/meshcoarsen.h
    DEPENDS meshcoarsen_shared ${CMAKE_SOURCE_DIR}/python/stage.py
    COMMENT "Staging the Python package in ${CMAKE_BINARY_DIR}/python" VERBATIM)
  add_test(NAME python COMMAND ${MCO_PYTHON} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  # alone: one of its tests times how long this thread waits for the library's
  set_tests_properties(python PROPERTIES RUN_SERIAL TRUE FIXTURES_REQUIRED meshes ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MCO_DATA_DIR=${MCO_DATA_DIR};MESHCOARSEN_PROGRAM=$<TARGET_FILE:meshcoarsen>")
endif()
