# Coverage-guided fuzzers (libFuzzer), built only with -DSHADOWLAB_FUZZ=ON and
# clang; tools/fuzz.sh configures, builds and runs them.
foreach(target fuzz_gltf fuzz_raster)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_gltf PRIVATE shadowlab_pipeline)
target_link_libraries(fuzz_raster PRIVATE shadowlab_raster)
