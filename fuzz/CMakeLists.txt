# libFuzzer targets for the readers (configure with CC=clang -DMCO_FUZZ=ON):
# fuzz_ply, fuzz_obj, fuzz_off, fuzz_stl and fuzz_gz (PLY inside gzip), each
# linking its own copy of the library compiled with the same sanitizers.
# Run them as described in fuzz/README.md.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MCO_FUZZ=ON needs clang (libFuzzer): configure with CC=clang")
endif()

set(MCO_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g -O1)

set(MCO_FUZZ_LIB_SOURCES ${MCO_SOURCES})
list(TRANSFORM MCO_FUZZ_LIB_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(mco_fuzz_objects OBJECT ${MCO_FUZZ_LIB_SOURCES})
target_include_directories(mco_fuzz_objects PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(mco_fuzz_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(mco_fuzz_objects PRIVATE ${MCO_WARNINGS} ${MCO_FUZZ_FLAGS})
target_link_libraries(mco_fuzz_objects PUBLIC ZLIB::ZLIB Threads::Threads m)

include(${CMAKE_CURRENT_SOURCE_DIR}/formats.cmake)
foreach(fmt ply obj off stl gz)
  mco_fuzz_format(${fmt} format gzip)
  add_executable(fuzz_${fmt} fuzz_reader.c)
  target_compile_definitions(fuzz_${fmt} PRIVATE MCO_FUZZ_FORMAT=${format} MCO_FUZZ_GZIP=${gzip})
  target_compile_options(fuzz_${fmt} PRIVATE ${MCO_WARNINGS} ${MCO_FUZZ_FLAGS})
  target_link_libraries(fuzz_${fmt} PRIVATE mco_fuzz_objects)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# the coarsening: small meshes made from the fuzzer's bytes (fuzz_coarsen.c)
add_executable(fuzz_coarsen fuzz_coarsen.c)
target_compile_options(fuzz_coarsen PRIVATE ${MCO_WARNINGS} ${MCO_FUZZ_FLAGS})
target_link_libraries(fuzz_coarsen PRIVATE mco_fuzz_objects)
target_link_options(fuzz_coarsen PRIVATE -fsanitize=fuzzer,address,undefined)
