# The bad-input corpus: broken files for every reader, made at test time by
# bad_input/make_bad_inputs.py into the build folder, each of which
# `meshcoarsen info` must refuse with exit code 3 and a located message.
# Included from tests/CMakeLists.txt.
add_test(NAME bad_input
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/check_bad_inputs.py
    $<TARGET_FILE:meshcoarsen> ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
