# Tests: unit tests on tiny meshes (C), property tests on ../shared/meshes,
# CLI tests (Python, standard library only), the bad-input corpus and the
# fuzz corpus replay.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/fuzz/replay.cmake)
  include(${CMAKE_SOURCE_DIR}/fuzz/replay.cmake)
endif()
