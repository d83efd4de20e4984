# techniques/: one algorithm per file pair, all behind techniques/technique.h.
add_library(shadowlab_techniques STATIC
  technique.cpp
  unshadowed.cpp
  planar_shadow.cpp
  light_depth_map.cpp
  shadow_map.cpp
  pcf.cpp
  cube_shadow_map.cpp
  depth_layers.cpp
  midpoint_shadow_map.cpp
  second_depth_shadow_map.cpp
  dual_depth_shadow_map.cpp
  cascade_splits.cpp
  cascaded_shadow_map.cpp
  cascade_measure.cpp
  raytraced_shadow.cpp
  shadow_volumes/volume_geometry.cpp
  shadow_volumes/volume_culling.cpp
  shadow_volumes/shadow_volume.cpp
  reflections/mirrors.cpp
  reflections/planar_reflection.cpp
  reflections/cube_map.cpp reflections/environment_probe.cpp reflections/environment_map.cpp reflections/parallax_cube_map.cpp
)
target_include_directories(shadowlab_techniques PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_techniques PUBLIC shadowlab_pipeline shadowlab_raster shadowlab_truth)
