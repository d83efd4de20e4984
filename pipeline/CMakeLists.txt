# pipeline/: scenes (glTF loading into plain data), cameras, lights, images
# and their I/O. Include paths start at the project root: "pipeline/scene.h".
add_library(shadowlab_pipeline STATIC
  scene.cpp
  scene_defaults.cpp
  default_scene.cpp
  image_io.cpp
  gltf_loader.cpp
  gltf_fs.cpp
  gltf_accessor.cpp
  gltf_nodes.cpp
  gltf_mesh.cpp
  gltf_images.cpp
  gltf_objects.cpp
  passes.cpp
  render_context.cpp
  blended_pass.cpp
)
target_include_directories(shadowlab_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(shadowlab_pipeline
  PUBLIC glm::glm shadowlab_raster
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::OpenImageIO fmt::fmt
)

add_subdirectory(truth)
add_subdirectory(report)
