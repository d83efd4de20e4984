# tools/: the shadowlab command.
add_library(shadowlab_cli STATIC
  cli_common.cpp
  render_command.cpp
  bench_command.cpp
  truth_command.cpp
  diff_common.cpp
  diff_command.cpp
  sweep_command.cpp
  cascades_command.cpp
  compare_command.cpp
)
target_include_directories(shadowlab_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_cli PUBLIC shadowlab_techniques shadowlab_truth shadowlab_report CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(shadowlab_cli PUBLIC SHADOWLAB_VERSION="${PROJECT_VERSION}")

add_executable(shadowlab shadowlab.cpp)
target_link_libraries(shadowlab PRIVATE shadowlab_cli)

# shadowlab-peer (tools/peer): the same passes on Mesa's llvmpipe, side by
# side (issue 8). Only where Debian's GL and EGL development packages are.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
  add_subdirectory(peer)
else()
  message(STATUS "shadowlab-peer not built: OpenGL/EGL not found (install libopengl-dev libegl-dev libgl1-mesa-dri)")
endif()
