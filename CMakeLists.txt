cmake_minimum_required(VERSION 3.25)
project(Sandglass VERSION 0.1.0 LANGUAGES CXX)

# ---- options -------------------------------------------------------------------------------------
option(SANDGLASS_TESTS "Build the GoogleTest suite" ON)
option(SANDGLASS_CUDA "Build the CUDA backend when nvcc is found" ON)
option(SANDGLASS_OSMESA "Offer OSMesa as a fallback OpenGL platform of the renderer (libosmesa6-dev)" ON)
option(SANDGLASS_NATIVE "Compile the C++ for this machine's CPU (-march=native): wider SIMD lanes in the CPU pair loop" ON)
set(SANDGLASS_CUDA_ARCHITECTURES "90" CACHE STRING "CUDA architectures to build for (90 = H100/H200)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Math functions never set errno here: without this, every sqrt() of the contact law carries a NaN
# check and a library call for errno, and two equal square roots cannot be merged.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
# Multiplies and adds are never fused into one rounding: a lane of the CPU pair loop then gives the
# scalar law's bits, with SANDGLASS_NATIVE or without.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
# SANDGLASS_NATIVE: the CPU backend's loops (core/backend/cpu, and the tests of its lanes) compile for
# this machine's instruction set, so that the contact law runs in AVX-512 or AVX2 lanes
# (core/backend/cpu/cpu_pair_lanes.h); the rest of the code stays generic. A binary for another machine
# is built with it OFF.
set(SANDGLASS_NATIVE_OPTIONS "")
if(SANDGLASS_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SANDGLASS_HAVE_MARCH_NATIVE)
  if(SANDGLASS_HAVE_MARCH_NATIVE)
    set(SANDGLASS_NATIVE_OPTIONS -march=native)
  endif()
endif()

# ---- dependencies (Debian 12 packages; tools/bootstrap.sh installs them) --------------------------
find_package(tomlplusplus REQUIRED)          # libtomlplusplus-dev
find_package(CLI11 REQUIRED)                 # libcli11-dev
find_package(glm REQUIRED)                   # libglm-dev
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # libeigen3-dev
find_package(nlohmann_json 3 REQUIRED)       # nlohmann-json3-dev
find_package(OpenMP REQUIRED COMPONENTS CXX) # libgomp (g++)

# ---- fuzzing: a build of the fuzz targets alone (clang, libFuzzer, ASan/UBSan; tools/fuzz.sh) ------
option(SANDGLASS_FUZZ "Build only the libFuzzer targets (configure with CXX=clang++)" OFF)
if(SANDGLASS_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# ---- CUDA: optional language ---------------------------------------------------------------------
set(SANDGLASS_HAVE_CUDA OFF)
if(SANDGLASS_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_ARCHITECTURES ${SANDGLASS_CUDA_ARCHITECTURES})
    find_package(CUDAToolkit REQUIRED)
    set(SANDGLASS_HAVE_CUDA ON)
    message(STATUS "Sandglass: CUDA backend enabled (${CMAKE_CUDA_COMPILER}, sm_${SANDGLASS_CUDA_ARCHITECTURES})")
  else()
    message(STATUS "Sandglass: nvcc not found, CUDA backend skipped")
  endif()
endif()

# ---- OSMesa: optional fallback OpenGL platform of the renderer ------------------------------------
set(SANDGLASS_HAVE_OSMESA OFF)
if(SANDGLASS_OSMESA)
  find_library(SANDGLASS_OSMESA_LIBRARY NAMES OSMesa)
  find_path(SANDGLASS_OSMESA_INCLUDE GL/osmesa.h)
  if(SANDGLASS_OSMESA_LIBRARY AND SANDGLASS_OSMESA_INCLUDE)
    set(SANDGLASS_HAVE_OSMESA ON)
  else()
    message(STATUS "Sandglass: OSMesa not found (libosmesa6-dev), the renderer offers EGL only")
  endif()
endif()

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(render/movie)
add_subdirectory(gui)
add_subdirectory(apps)

if(SANDGLASS_TESTS)
  find_package(GTest REQUIRED)               # libgtest-dev
  enable_testing()
  add_subdirectory(tests)
endif()
