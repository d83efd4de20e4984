# pipeline/truth/: the Embree 3 ground truth. A library of its own so that
# only what links shadowlab_truth sees Embree; its interface is
# ground_truth.h (embree_scene.h is private to this folder).
add_library(shadowlab_truth STATIC
  embree_scene.cpp
  ground_truth.cpp
)
target_include_directories(shadowlab_truth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_truth
  PUBLIC shadowlab_pipeline
  PRIVATE embree
)
