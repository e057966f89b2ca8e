# The validation and benchmark scenes and the Chung & Ooi reference values are compiled into the
# binary so that `sandglass validate` and `sandglass bench` work from any folder (as the default scene
# is, see core/CMakeLists.txt).
file(GLOB SANDGLASS_VALIDATION_SCENES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/scenes/validation/*.toml
  ${PROJECT_SOURCE_DIR}/assets/scenes/bench/*.toml)
# tools/plot_accuracy.py goes in too: `sandglass accuracy` writes it beside accuracy.csv and runs it.
set(SANDGLASS_VALIDATION_FILES ${SANDGLASS_VALIDATION_SCENES} ${PROJECT_SOURCE_DIR}/tests/data/chung_ooi_reference.toml
  ${PROJECT_SOURCE_DIR}/tools/plot_accuracy.py)
list(JOIN SANDGLASS_VALIDATION_FILES "|" SANDGLASS_VALIDATION_INPUTS)
set(SANDGLASS_VALIDATION_EMBED_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_validation_files.cpp)
add_custom_command(
  OUTPUT ${SANDGLASS_VALIDATION_EMBED_OUT}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${SANDGLASS_VALIDATION_INPUTS}" -DOUTPUT=${SANDGLASS_VALIDATION_EMBED_OUT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sandglass/embed_files.cmake
  DEPENDS ${SANDGLASS_VALIDATION_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/sandglass/embed_files.cmake
  COMMENT "Embedding the validation scenes and reference values"
  VERBATIM)

add_executable(sandglass
  sandglass/main.cpp
  sandglass/progress.cpp
  sandglass/commands.cpp
  sandglass/frame_flags.cpp
  sandglass/replica_run.cpp
  sandglass/run_checkpoints.cpp
  sandglass/run_identity.cpp
  sandglass/interrupts.cpp
  sandglass/output_folder.cpp
  sandglass/validate.cpp
  sandglass/validate_cases.cpp
  sandglass/bench_command.cpp
  sandglass/sweep_command.cpp
  sandglass/study_command.cpp
  sandglass/study_flags.cpp
  sandglass/study_printout.cpp
  sandglass/study_ranks.cpp
  sandglass/study_checkpoints.cpp
  sandglass/study_resume.cpp
  sandglass/accuracy_command.cpp
  sandglass/accuracy_options.cpp
  sandglass/render_args.cpp
  sandglass/render_command.cpp
  sandglass/snapshot_drawing.cpp
  sandglass/gui_command.cpp
  sandglass/ensemble_command.cpp
  sandglass/child_runs.cpp
  ${SANDGLASS_VALIDATION_EMBED_OUT})
target_include_directories(sandglass PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sandglass PRIVATE sandglass_core sandglass_render sandglass_gui_logic CLI11::CLI11 tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json)
target_compile_options(sandglass PRIVATE -Wall -Wextra -Wpedantic)

# `mpirun -n K sandglass study ...` splits a study's replicas over MPI ranks (Debian's libopenmpi-dev,
# which tools/bootstrap.sh installs). Without MPI, or with -DSANDGLASS_MPI=OFF (a binary to carry to a
# machine without OpenMPI's libraries), a study runs as one process and refuses to run under mpirun.
option(SANDGLASS_MPI "Link MPI for sandglass study over several ranks" ON)
if(SANDGLASS_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only: no deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
endif()
if(SANDGLASS_MPI AND MPI_CXX_FOUND)
  message(STATUS "Sandglass: MPI for sandglass study (${MPI_CXX_LIBRARIES})")
  target_link_libraries(sandglass PRIVATE MPI::MPI_CXX)
  set_source_files_properties(sandglass/study_ranks.cpp PROPERTIES COMPILE_DEFINITIONS SANDGLASS_WITH_MPI)
  set(SANDGLASS_CLI_MPI ON PARENT_SCOPE)  # the tests of `mpirun sandglass study` run only then
else()
  message(STATUS "Sandglass: no MPI; sandglass study runs as one process")
endif()
if(SANDGLASS_HAVE_MOVIE)  # --movie (render/movie, FFmpeg)
  target_link_libraries(sandglass PRIVATE sandglass_movie)
  target_compile_definitions(sandglass PRIVATE SANDGLASS_WITH_MOVIE)
endif()
if(SANDGLASS_HAVE_GUI)  # `sandglass gui` (gui/, GLFW)
  target_link_libraries(sandglass PRIVATE sandglass_gui)
  target_compile_definitions(sandglass PRIVATE SANDGLASS_WITH_GUI)
endif()
