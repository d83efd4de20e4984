# Tests of pipeline/: scene types, glTF loading (real scenes, hand-made
# malformed files, the Khronos validator corpus), default scene, image I/O.
set(SHADOWLAB_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding scenes/ and gltf-validator-corpus/ (tests skip when absent)")

add_executable(test_pipeline
  gltf_fixture.cpp
  mesh_checks.cpp
  test_scene_types.cpp
  test_default_scene.cpp
  test_image_io.cpp
  test_gltf_features.cpp
  test_gltf_malformed.cpp
  test_gltf_mutations.cpp
  test_shared_scenes.cpp
  test_validator_corpus.cpp
)
target_link_libraries(test_pipeline PRIVATE
  shadowlab_pipeline GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(test_pipeline PRIVATE SHADOWLAB_SHARED_DIR="${SHADOWLAB_SHARED_DIR}")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)
