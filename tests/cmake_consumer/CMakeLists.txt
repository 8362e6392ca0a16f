# A program of another project that uses meshcoarsen through CMake: the
# installed package (find_package, CMAKE_PREFIX_PATH at the install), or,
# with -DMCO_SOURCE=REPOSITORY, the repository's sources through
# FetchContent (which adds them as a subdirectory). tests/install_test.sh builds and runs it each way,
# in C (app) and in C++ (app_cxx).
cmake_minimum_required(VERSION 3.16)
project(meshcoarsen_consumer LANGUAGES C CXX)

if(MCO_SOURCE)
  # as with GIT_REPOSITORY and GIT_TAG in place of SOURCE_DIR
  include(FetchContent)
  FetchContent_Declare(meshcoarsen SOURCE_DIR ${MCO_SOURCE})
  FetchContent_MakeAvailable(meshcoarsen)
  set(expected "")
else()
  find_package(meshcoarsen 0.1 CONFIG REQUIRED)
  set(expected "${meshcoarsen_VERSION}")
endif()

add_executable(app ../cmake_consumer_app.c)
target_compile_definitions(app PRIVATE EXPECTED_VERSION="${expected}")
target_link_libraries(app PRIVATE meshcoarsen::meshcoarsen)

# the same from C++ (the header's extern "C", no warning of g++'s)
add_executable(app_cxx ../cmake_consumer_app.cpp)
set_target_properties(app_cxx PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(app_cxx PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(app_cxx PRIVATE meshcoarsen::meshcoarsen)
