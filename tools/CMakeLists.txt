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
