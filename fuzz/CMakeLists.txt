# libFuzzer targets over what reads files a user gives Sandglass: the scene loader and the VTU reader.
# Built alone (SANDGLASS_FUZZ=ON, clang), with AddressSanitizer and UndefinedBehaviorSanitizer; run
# by tools/fuzz.sh over the corpus of fuzz/corpus (seeded from assets/ and tests/data/).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SANDGLASS_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
set(SANDGLASS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# What the two readers need of core: the scene folder, I/O and the state (no backends, no OpenMP).
file(GLOB SANDGLASS_FUZZ_CORE CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/core/scene/*.cpp ${PROJECT_SOURCE_DIR}/core/io/*.cpp ${PROJECT_SOURCE_DIR}/core/state/*.cpp
  ${PROJECT_SOURCE_DIR}/core/physics/*.cpp)
add_library(sandglass_fuzz_core STATIC ${SANDGLASS_FUZZ_CORE})
target_include_directories(sandglass_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_fuzz_core PUBLIC glm::glm tomlplusplus::tomlplusplus Eigen3::Eigen nlohmann_json::nlohmann_json)
# The library is instrumented for coverage and the sanitizers, but has no main of its own.
target_compile_options(sandglass_fuzz_core PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

foreach(target scene_loader vtu_reader)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE sandglass_fuzz_core)
  target_compile_options(fuzz_${target} PRIVATE ${SANDGLASS_FUZZ_FLAGS})
  target_link_options(fuzz_${target} PRIVATE ${SANDGLASS_FUZZ_FLAGS})
endforeach()
