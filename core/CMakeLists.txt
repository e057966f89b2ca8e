# sandglass_core: particle state, physics, backends, scenes, statistics, I/O. Never includes render/ or gui/.
file(GLOB_RECURSE SANDGLASS_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SANDGLASS_CORE_SOURCES EXCLUDE REGEX "/backend/cuda/")

# The default scene is compiled into the binary so that `sandglass run` works from any folder.
set(SANDGLASS_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/assets/scenes/hopper_default.toml)
set(SANDGLASS_EMBED_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_default_scene.cpp)
add_custom_command(
  OUTPUT ${SANDGLASS_EMBED_OUT}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SANDGLASS_DEFAULT_SCENE} -DOUTPUT=${SANDGLASS_EMBED_OUT}
          -P ${PROJECT_SOURCE_DIR}/tools/embed_text.cmake
  DEPENDS ${SANDGLASS_DEFAULT_SCENE} ${PROJECT_SOURCE_DIR}/tools/embed_text.cmake
  COMMENT "Embedding the default scene")

add_library(sandglass_core STATIC ${SANDGLASS_CORE_SOURCES} ${SANDGLASS_EMBED_OUT})
target_include_directories(sandglass_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_core
  PUBLIC glm::glm OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(sandglass_core PRIVATE -Wall -Wextra -Wpedantic)
