# One GoogleTest binary; the folders mirror the source layout (tests/core/physics ↔ core/physics, …,
# tests/tools ↔ tools/).
file(GLOB_RECURSE SANDGLASS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
# The movie tests need the encoder (built when FFmpeg's development files are found) and, at run time,
# the ffmpeg and ffprobe programs (tools/bootstrap.sh installs both).
if(NOT SANDGLASS_HAVE_MOVIE)
  list(FILTER SANDGLASS_TEST_SOURCES EXCLUDE REGEX "/render/movie/|/apps/test_movie_flags\\.cpp$|/apps/test_cli_movie\\.cpp$")
endif()
# stb_image (libstb-dev) decodes the PNG plots in tests/tools; without it (a machine that only runs
# simulations) those tests skip themselves.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb)
find_library(STB_LIBRARY stb)
add_executable(sandglass_tests ${SANDGLASS_TEST_SOURCES})
# The lanes' tests for the width the CPU backend has (SANDGLASS_NATIVE, top-level CMakeLists.txt).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/backend/cpu/test_cpu_pair_lanes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/core/backend/cpu/test_cpu_wall_lanes.cpp PROPERTIES COMPILE_OPTIONS "${SANDGLASS_NATIVE_OPTIONS}")
target_include_directories(sandglass_tests PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sandglass_tests PRIVATE sandglass_core sandglass_render sandglass_gui_logic GTest::gtest GTest::gtest_main
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
if(SANDGLASS_HAVE_MOVIE)
  target_link_libraries(sandglass_tests PRIVATE sandglass_movie CLI11::CLI11)
endif()
if(STB_INCLUDE_DIR AND STB_LIBRARY)
  target_include_directories(sandglass_tests PRIVATE ${STB_INCLUDE_DIR})
  target_link_libraries(sandglass_tests PRIVATE ${STB_LIBRARY})
  target_compile_definitions(sandglass_tests PRIVATE SANDGLASS_HAVE_STB=1)
else()
  message(STATUS "Sandglass tests: libstb-dev not found, the PNG plot tests will skip")
endif()
# The checkout's paths go into support/paths.cpp alone: the other objects stay the same wherever the
# checkout is (a compiler cache shares them between checkouts).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SANDGLASS_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";SANDGLASS_CLI=\"$<TARGET_FILE:sandglass>\"")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/support/paths.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(SANDGLASS_CLI_MPI)
  target_compile_definitions(sandglass_tests PRIVATE SANDGLASS_CLI_MPI=1)
endif()
add_dependencies(sandglass_tests sandglass)
include(GoogleTest)
gtest_discover_tests(sandglass_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# tools/check_format.sh run on a throw-away git repository (needs bash, git and clang-format 14; without
# clang-format 14 or git it exits 77 and ctest reports it skipped).
add_test(NAME CheckFormat.Script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_check_format.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/check_format_scratch)
set_tests_properties(CheckFormat.Script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# tools/bootstrap.sh's demo and test jobs configure one build folder in either order as each alone
# (configures only, in throw-away folders; needs cmake and ninja, about a minute).
add_test(NAME Bootstrap.JobsConfigureInEitherOrder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_bootstrap_configure.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bootstrap_configure_scratch)
set_tests_properties(Bootstrap.JobsConfigureInEitherOrder PROPERTIES TIMEOUT 300)
