# raster/: the device. Knows nothing of files, scenes or lights.
add_library(shadowlab_raster STATIC
  framebuffer.cpp
  render_state.cpp
  stage1_vertex.cpp
  stage2_clip.cpp
  stage3_setup.cpp
  stage4_bin.cpp
  stage5_coverage.cpp
  stage5_depth_only.cpp
  stage5_wrapping_stencil.cpp
  worker_pool.cpp
  rasterizer.cpp
)
target_include_directories(shadowlab_raster PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_raster PUBLIC glm::glm PRIVATE Threads::Threads)
# Stage 5's 8-column windows (stage5_spans.h) are 32-byte vectors, which GCC
# and Clang warn they would pass differently with AVX than without. Its
# helpers are all always_inline and its lambdas take them by reference, so
# none is passed by value between code built for different instruction sets.
target_compile_options(shadowlab_raster PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>)
# The shadow volumes' rows that need a depth per pixel are short (1.2 columns
# on the spheres): GCC's vectorised version of that loop, once its step is
# chosen without a branch, made the peer's spheres stencil pass 4 % slower
# than the scalar loop (152 against 146 ms). The file's other long loops step
# the stencil in explicit 16-byte vectors instead.
set_source_files_properties(stage5_wrapping_stencil.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-vectorize)
