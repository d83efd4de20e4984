add_executable(test_techniques
  test_cube_shadow_map.cpp
  test_pcf.cpp
  test_depth_layer_shadow_maps.cpp
  test_cascaded_shadow_map.cpp
  test_planar_reflection.cpp
  test_planar_shadow.cpp
  test_raytraced_shadow.cpp
  test_shadow_map.cpp
  test_shadow_map_bias.cpp
  test_shadow_volume.cpp
  test_shadow_volume_culling.cpp
  test_shadow_volume_counts.cpp
  test_unshadowed.cpp
  test_cube_map.cpp test_environment_map.cpp
)
target_link_libraries(test_techniques PRIVATE shadowlab_techniques shadowlab_truth shadowlab_report GTest::gtest_main)
target_compile_definitions(test_techniques PRIVATE SHADOWLAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
gtest_discover_tests(test_techniques DISCOVERY_TIMEOUT 60)
