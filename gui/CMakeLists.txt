# gui/: the interactive front end. sandglass_gui_logic has no OpenGL (command queue, simulation runner,
# scene edits, picking, script parser, view settings, live plots, frame overlays) and is tested on its
# own; sandglass_gui adds the GLFW window (a GlContext backend), Dear ImGui's GLFW and OpenGL 3
# backends (compiled into Debian's libimgui.a) and the panels.
file(GLOB SANDGLASS_GUI_LOGIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SANDGLASS_GUI_LOGIC_SOURCES EXCLUDE REGEX "/(glfw_window_context|gui_app|gui_panels|gui_run)\\.cpp$")
add_library(sandglass_gui_logic STATIC ${SANDGLASS_GUI_LOGIC_SOURCES})
target_include_directories(sandglass_gui_logic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_gui_logic PUBLIC sandglass_core sandglass_render PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(sandglass_gui_logic PRIVATE -Wall -Wextra -Wpedantic)

find_package(glfw3 3.3 QUIET)  # libglfw3-dev
set(SANDGLASS_HAVE_GUI OFF PARENT_SCOPE)
if(NOT glfw3_FOUND)
  message(STATUS "Sandglass: GLFW not found (libglfw3-dev), `sandglass gui` is not built")
  return()
endif()
set(SANDGLASS_HAVE_GUI ON PARENT_SCOPE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GUI_IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(sandglass_gui STATIC glfw_window_context.cpp gui_app.cpp gui_panels.cpp gui_run.cpp)
target_link_libraries(sandglass_gui PUBLIC sandglass_gui_logic PRIVATE glfw PkgConfig::GUI_IMGUI ${CMAKE_DL_LIBS})
target_compile_options(sandglass_gui PRIVATE -Wall -Wextra -Wpedantic)
if(SANDGLASS_HAVE_MOVIE)  # the movie button (render/movie)
  target_link_libraries(sandglass_gui PRIVATE sandglass_movie)
  target_compile_definitions(sandglass_gui PRIVATE SANDGLASS_WITH_MOVIE)
endif()
