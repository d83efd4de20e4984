# The hostile-input corpus (hostile_corpus.h) and its consumers: the loader
# and every technique in-process, and the command line end to end.
add_library(shadowlab_hostile_corpus STATIC hostile_corpus.cpp)
target_link_libraries(shadowlab_hostile_corpus PUBLIC shadowlab_test_gltf)

add_executable(make_hostile_corpus make_hostile_corpus.cpp)
target_link_libraries(make_hostile_corpus PRIVATE shadowlab_hostile_corpus)

add_executable(test_hostile test_hostile_corpus.cpp)
target_link_libraries(test_hostile PRIVATE shadowlab_hostile_corpus shadowlab_techniques shadowlab_truth
                      GTest::gtest_main)
gtest_discover_tests(test_hostile DISCOVERY_TIMEOUT 60)

add_test(NAME hostile_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cli_test.sh $<TARGET_FILE:shadowlab>
                 $<TARGET_FILE:make_hostile_corpus>)
set_tests_properties(hostile_cli PROPERTIES TIMEOUT 900)
