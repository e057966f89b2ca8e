# sandglass_render: the headless OpenGL renderer. Stage 1 (RenderScene, cameras, colour maps, overlay and
# wall geometry) has no OpenGL; stage 2 (render/gl/) draws it in an EGL or OSMesa context.
find_package(OpenGL REQUIRED COMPONENTS EGL)  # libegl-dev (glvnd); the GL functions are loaded at run time
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # libimgui-dev (static core, fonts, draw lists)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)      # libstb-dev (stb_image_write, stb_image)

file(GLOB SANDGLASS_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
list(FILTER SANDGLASS_RENDER_SOURCES EXCLUDE REGEX "/gl/(osmesa_context|cuda_instance_buffer)\\.cpp$")

add_library(sandglass_render STATIC ${SANDGLASS_RENDER_SOURCES})
target_include_directories(sandglass_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_render PUBLIC sandglass_core PRIVATE OpenGL::EGL PkgConfig::IMGUI PkgConfig::STB)
target_compile_options(sandglass_render PRIVATE -Wall -Wextra -Wpedantic)

if(SANDGLASS_HAVE_OSMESA)
  target_sources(sandglass_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gl/osmesa_context.cpp)
  target_compile_definitions(sandglass_render PRIVATE SANDGLASS_WITH_OSMESA)
  target_link_libraries(sandglass_render PRIVATE ${CMAKE_DL_LIBS})  # libOSMesa is dlopen()ed when chosen
endif()

# CUDA–OpenGL interop: the instance buffer mapped into CUDA so the backend packs grains on the device.
if(SANDGLASS_HAVE_CUDA)
  target_sources(sandglass_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gl/cuda_instance_buffer.cpp)
  target_compile_definitions(sandglass_render PUBLIC SANDGLASS_RENDER_CUDA_INTEROP)
  target_link_libraries(sandglass_render PUBLIC CUDA::cudart_static)
endif()
