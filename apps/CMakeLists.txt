add_executable(sandglass
  sandglass/main.cpp
  sandglass/progress.cpp
  sandglass/commands.cpp)
target_include_directories(sandglass PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass PRIVATE sandglass_core CLI11::CLI11)
target_compile_options(sandglass PRIVATE -Wall -Wextra -Wpedantic)
