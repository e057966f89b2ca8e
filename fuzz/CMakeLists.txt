# libFuzzer targets over what reads files a user gives Sandglass: the scene loader, the VTU reader and
# the checkpoint reader (with the restore into a run of its scene).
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

# The checkpoint target restores into a Simulation: the simulation, the CPU backend, the neighbour
# lists and the statistics too, and the build's version, which a checkpoint must match. They are built
# without -fopenmp (clang 14 refuses the CPU backend's `omp parallel` inside generic lambdas), so their
# parallel regions run on one thread; the omp_* calls link to libomp.
file(GLOB SANDGLASS_FUZZ_SIM CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/core/backend/*.cpp ${PROJECT_SOURCE_DIR}/core/backend/cpu/*.cpp
  ${PROJECT_SOURCE_DIR}/core/neighbor/*.cpp ${PROJECT_SOURCE_DIR}/core/stats/*.cpp ${PROJECT_SOURCE_DIR}/core/sim/*.cpp)
list(FILTER SANDGLASS_FUZZ_SIM EXCLUDE REGEX "/core/sim/(bench|accuracy_table|hopper_accuracy|hopper_reference|impact_run)\\.cpp$")
# cpu_forces.cpp is GCC's C++ (vector extensions: __builtin_shuffle, references to vector lanes): it is
# compiled by g++, without the fuzzer's instrumentation, and linked in as an object.
list(FILTER SANDGLASS_FUZZ_SIM EXCLUDE REGEX "/cpu_forces\\.cpp$")
find_program(SANDGLASS_FUZZ_GXX NAMES g++ REQUIRED)
set(SANDGLASS_FUZZ_FORCES ${CMAKE_CURRENT_BINARY_DIR}/cpu_forces_gxx.o)
file(GLOB SANDGLASS_FUZZ_FORCES_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/*/*.h ${PROJECT_SOURCE_DIR}/core/*/*/*.h)
add_custom_command(OUTPUT ${SANDGLASS_FUZZ_FORCES}
  COMMAND ${SANDGLASS_FUZZ_GXX} -std=c++17 -O1 -g -fno-math-errno -ffp-contract=off -I${PROJECT_SOURCE_DIR}
          -c ${PROJECT_SOURCE_DIR}/core/backend/cpu/cpu_forces.cpp -o ${SANDGLASS_FUZZ_FORCES}
  DEPENDS ${PROJECT_SOURCE_DIR}/core/backend/cpu/cpu_forces.cpp ${SANDGLASS_FUZZ_FORCES_HEADERS}
  COMMENT "Compiling cpu_forces.cpp with g++")
set_source_files_properties(${SANDGLASS_FUZZ_FORCES} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
set(SANDGLASS_FUZZ_VERSION ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass_version.cpp)
add_custom_target(sandglass_fuzz_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SANDGLASS_FUZZ_VERSION}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/tools/version_source.cmake
  BYPRODUCTS ${SANDGLASS_FUZZ_VERSION})
add_library(sandglass_fuzz_sim STATIC ${SANDGLASS_FUZZ_SIM} ${SANDGLASS_FUZZ_VERSION} ${SANDGLASS_FUZZ_FORCES})
add_dependencies(sandglass_fuzz_sim sandglass_fuzz_version_source)
target_link_libraries(sandglass_fuzz_sim PUBLIC sandglass_fuzz_core ${OpenMP_CXX_LIBRARIES})
target_compile_options(sandglass_fuzz_sim PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

foreach(target scene_loader vtu_reader checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  if(target STREQUAL "checkpoint")
    target_link_libraries(fuzz_${target} PRIVATE sandglass_fuzz_sim)
    target_compile_definitions(fuzz_${target} PRIVATE
                               SANDGLASS_FUZZ_SCENE="${PROJECT_SOURCE_DIR}/tests/data/scenes/small_hopper.toml")
  else()
    target_link_libraries(fuzz_${target} PRIVATE sandglass_fuzz_core)
  endif()
  target_compile_options(fuzz_${target} PRIVATE ${SANDGLASS_FUZZ_FLAGS})
  target_link_options(fuzz_${target} PRIVATE ${SANDGLASS_FUZZ_FLAGS})
endforeach()
