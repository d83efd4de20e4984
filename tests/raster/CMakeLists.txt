# Rasterizer test suite: GL 4.5 semantics checked against closed forms
# (analytic pixel sets, plane depths, stencil arithmetic), see tolerances.h.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_raster
  test_bin.cpp
  test_blend.cpp
  test_clip.cpp
  test_cull.cpp
  test_debug_pixel.cpp
  test_depth.cpp
  test_determinism.cpp
  test_fill_rule.cpp
  test_framebuffer.cpp
  test_interpolation.cpp
  test_polygon_offset.cpp
  test_referenced_vertices.cpp
  test_run_shader.cpp
  test_shaded_vertices.cpp
  test_small_triangles.cpp
  test_stencil.cpp
  test_stencil_op_value.cpp
  test_visible_only.cpp
  test_volume_stencil.cpp
  test_worker_pool.cpp
)
target_include_directories(test_raster PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_raster PRIVATE shadowlab_raster GTest::gtest_main)
gtest_discover_tests(test_raster DISCOVERY_TIMEOUT 60)
