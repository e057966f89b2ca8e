# sandglass_movie: the MP4 movie encoder (FFmpeg libraries: H.264 via libx264, libswscale, MP4 muxer).
# No OpenGL here: it takes RGBA frames through render/frame_sink.h. Built when pkg-config finds FFmpeg's
# development files (Debian 12: libavcodec-dev libavformat-dev libswscale-dev libavutil-dev; see
# tools/bootstrap.sh); SANDGLASS_HAVE_MOVIE tells the rest of the build.
find_package(PkgConfig)
set(SANDGLASS_HAVE_MOVIE OFF PARENT_SCOPE)
if(NOT PKG_CONFIG_FOUND)
  message(STATUS "Sandglass: pkg-config not found, movie encoder skipped")
  return()
endif()
pkg_check_modules(SANDGLASS_FFMPEG IMPORTED_TARGET
  libavcodec>=59 libavformat>=59 libswscale>=6 libavutil>=57)
if(NOT SANDGLASS_FFMPEG_FOUND)
  message(STATUS "Sandglass: FFmpeg development files not found, movie encoder skipped")
  return()
endif()
set(SANDGLASS_HAVE_MOVIE ON PARENT_SCOPE)
message(STATUS "Sandglass: movie encoder enabled (libavcodec ${SANDGLASS_FFMPEG_libavcodec_VERSION})")

find_package(Threads REQUIRED)
add_library(sandglass_movie STATIC movie_settings.cpp mp4_writer.cpp movie_encoder.cpp)
target_include_directories(sandglass_movie PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass_movie PUBLIC sandglass_core Threads::Threads PRIVATE PkgConfig::SANDGLASS_FFMPEG)
target_compile_options(sandglass_movie PRIVATE -Wall -Wextra -Wpedantic)

# The encoder benchmark (docs/benchmarks.md): synthetic 1080p frames of grains, frames/s of the encoder.
add_executable(sandglass_movie_bench movie_bench.cpp)
target_link_libraries(sandglass_movie_bench PRIVATE sandglass_movie CLI11::CLI11)
target_compile_options(sandglass_movie_bench PRIVATE -Wall -Wextra -Wpedantic)
