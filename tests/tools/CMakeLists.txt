# End-to-end tests of the shadowlab command: exit codes, messages, outputs.
add_test(NAME cli_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:shadowlab> ${PROJECT_SOURCE_DIR}/../shared)
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 600)

# Every shared scene rendered with every foundation technique; shadow volumes on zdm2.
add_executable(test_scenes test_scenes.cpp)
target_link_libraries(test_scenes PRIVATE shadowlab_techniques shadowlab_truth shadowlab_report GTest::gtest_main)
target_compile_definitions(test_scenes PRIVATE SHADOWLAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
gtest_discover_tests(test_scenes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Same bytes for 1, 2 and 7 threads and across runs, for every technique.
add_test(NAME determinism_gate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/determinism_gate.sh $<TARGET_FILE:shadowlab> ${PROJECT_SOURCE_DIR}/../shared)
set_tests_properties(determinism_gate PROPERTIES TIMEOUT 900)

# The llvmpipe peer (tools/peer, issue 8) where it is built: the depth pass
# of the default scene runs, and llvmpipe covers the same texels within a
# few. Never needed: skipped where Mesa's GL and EGL packages are missing.
if(TARGET shadowlab-peer)
  add_test(NAME peer_depth_smoke COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peer_smoke.sh $<TARGET_FILE:shadowlab-peer>)
  set_tests_properties(peer_depth_smoke PROPERTIES TIMEOUT 30)
endif()
