# Tests of pipeline/: scene types, glTF loading (real scenes, edits of valid
# assets, the Khronos validator corpus), default scene, image I/O. The
# malformed and hostile files are in tests/hostile/.
set(SHADOWLAB_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding scenes/ and gltf-validator-corpus/ (tests skip when absent)")

# Small glTF files built in code, shared with the hostile-input corpus.
add_library(shadowlab_test_gltf STATIC gltf_fixture.cpp)
target_link_libraries(shadowlab_test_gltf PUBLIC glm::glm nlohmann_json::nlohmann_json)
target_compile_definitions(shadowlab_test_gltf PRIVATE SHADOWLAB_SHARED_DIR="${SHADOWLAB_SHARED_DIR}")

add_executable(test_pipeline
  mesh_checks.cpp
  test_scene_types.cpp
  test_default_scene.cpp
  test_box_field_scene.cpp
  test_image_io.cpp
  test_gltf_features.cpp
  test_gltf_mutations.cpp
  test_shared_scenes.cpp
  test_validator_corpus.cpp
)
target_link_libraries(test_pipeline PRIVATE
  shadowlab_pipeline shadowlab_test_gltf GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(test_pipeline PRIVATE SHADOWLAB_SHARED_DIR="${SHADOWLAB_SHARED_DIR}")
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60)
