# Replays the fuzz corpus (fuzz/corpus/<fmt>/: seeds and regression inputs)
# through the fuzz entry point, without libFuzzer, in the normal build:
# one program per reader, fuzz_replay_<fmt>, and one ctest test of that name.
# Included from tests/CMakeLists.txt.
set(MCO_FUZZ_DIR ${PROJECT_SOURCE_DIR}/fuzz)
include(${PROJECT_SOURCE_DIR}/fuzz/formats.cmake)
foreach(fmt ply obj off stl gz)
  mco_fuzz_format(${fmt} format gzip)
  add_executable(fuzz_replay_${fmt} ${MCO_FUZZ_DIR}/fuzz_reader.c ${MCO_FUZZ_DIR}/replay.c)
  target_compile_definitions(fuzz_replay_${fmt} PRIVATE MCO_FUZZ_FORMAT=${format}
    MCO_FUZZ_GZIP=${gzip})
  target_compile_options(fuzz_replay_${fmt} PRIVATE ${MCO_WARNINGS})
  target_link_libraries(fuzz_replay_${fmt} PRIVATE meshcoarsen_static)
  add_test(NAME fuzz_replay_${fmt}
    COMMAND fuzz_replay_${fmt} ${MCO_FUZZ_DIR}/corpus/${fmt})
endforeach()
add_executable(fuzz_replay_coarsen ${MCO_FUZZ_DIR}/fuzz_coarsen.c ${MCO_FUZZ_DIR}/replay.c)
target_compile_options(fuzz_replay_coarsen PRIVATE ${MCO_WARNINGS})
target_link_libraries(fuzz_replay_coarsen PRIVATE meshcoarsen_static)
add_test(NAME fuzz_replay_coarsen COMMAND fuzz_replay_coarsen ${MCO_FUZZ_DIR}/corpus/coarsen)
