# techniques/: one algorithm per file pair, all behind techniques/technique.h.
add_library(shadowlab_techniques STATIC
  technique.cpp
  unshadowed.cpp
  planar_shadow.cpp
  light_depth_map.cpp
  shadow_map.cpp
  raytraced_shadow.cpp
)
target_include_directories(shadowlab_techniques PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_techniques PUBLIC shadowlab_pipeline shadowlab_raster shadowlab_truth)
