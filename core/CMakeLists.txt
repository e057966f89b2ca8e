# sandglass_core: particle state, physics, backends, scenes, statistics, I/O. Never includes render/ or gui/.
file(GLOB_RECURSE SANDGLASS_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SANDGLASS_CORE_SOURCES EXCLUDE REGEX "/backend/cuda/")

# A text file compiled into the binary as `const char* sg::FUNCTION()` (declared in HEADER), generated
# into OUT by tools/embed_text.cmake.
function(sandglass_embed_text INPUT OUT FUNCTION HEADER)
  add_custom_command(
    OUTPUT ${OUT}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${INPUT} -DOUTPUT=${OUT} -DFUNCTION=${FUNCTION} -DHEADER=${HEADER}
            -P ${PROJECT_SOURCE_DIR}/tools/embed_text.cmake
    DEPENDS ${INPUT} ${PROJECT_SOURCE_DIR}/tools/embed_text.cmake
    COMMENT "Embedding ${INPUT}")
endfunction()
# The default scene, so that `sandglass run` works from any folder.
set(SANDGLASS_EMBED_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_default_scene.cpp)
sandglass_embed_text(${PROJECT_SOURCE_DIR}/assets/scenes/hopper_default.toml ${SANDGLASS_EMBED_OUT}
  embedded_default_scene core/scene/embedded_scene.h)
# docs/scenes.md, the scene file reference: its key tables give `sandglass default-scene --all`
# (core/scene/scene_template.h).
set(SANDGLASS_REFERENCE_EMBED_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scene_reference.cpp)
sandglass_embed_text(${PROJECT_SOURCE_DIR}/docs/scenes.md ${SANDGLASS_REFERENCE_EMBED_OUT}
  embedded_scene_reference core/scene/scene_reference.h)

# The build's version (project version + git describe), refreshed at every build (tools/version_source.cmake).
set(SANDGLASS_VERSION_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/sandglass_version.cpp)
add_custom_target(sandglass_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SANDGLASS_VERSION_OUT}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/tools/version_source.cmake
  BYPRODUCTS ${SANDGLASS_VERSION_OUT}
  COMMENT "Stamping the build's version")

add_library(sandglass_core STATIC ${SANDGLASS_CORE_SOURCES} ${SANDGLASS_EMBED_OUT} ${SANDGLASS_REFERENCE_EMBED_OUT}
  ${SANDGLASS_VERSION_OUT})
add_dependencies(sandglass_core sandglass_version_source)
target_include_directories(sandglass_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_core
  PUBLIC glm::glm OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(sandglass_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
# The CPU backend for this machine's SIMD (SANDGLASS_NATIVE, top-level CMakeLists.txt).
file(GLOB SANDGLASS_CPU_BACKEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/backend/cpu/*.cpp)
set_source_files_properties(${SANDGLASS_CPU_BACKEND_SOURCES} PROPERTIES COMPILE_OPTIONS "${SANDGLASS_NATIVE_OPTIONS}")

# CUDA backend: the same physics headers, compiled by nvcc into kernels.
if(SANDGLASS_HAVE_CUDA)
  file(GLOB SANDGLASS_CUDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/backend/cuda/*.cu)
  target_sources(sandglass_core PRIVATE ${SANDGLASS_CUDA_SOURCES})
  target_compile_definitions(sandglass_core PUBLIC SANDGLASS_WITH_CUDA)
  # GLM's defaulted constructors trip nvcc's "annotation ignored" warning 20012; it is harmless.
  target_compile_options(sandglass_core PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:-Xcudafe=--diag_suppress=20012 -Xcompiler=-Wall --expt-relaxed-constexpr>)
  set_target_properties(sandglass_core PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  target_link_libraries(sandglass_core PUBLIC CUDA::cudart_static)
endif()
