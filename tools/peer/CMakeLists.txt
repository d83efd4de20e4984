# tools/peer/: shadowlab-peer, the llvmpipe side of issue 8's benchmark
# (tools/llvmpipe_bench.sh). Added by tools/CMakeLists.txt only where
# OpenGL::OpenGL (libopengl-dev) and OpenGL::EGL (libegl-dev) are found.
add_executable(shadowlab-peer
  peer_main.cpp
  peer_inputs.cpp
  shadowlab_side.cpp
  gl_peer.cpp
  agreement.cpp
)
target_link_libraries(shadowlab-peer PRIVATE shadowlab_cli OpenGL::OpenGL OpenGL::EGL)
