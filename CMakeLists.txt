cmake_minimum_required(VERSION 3.25)
project(shadowlab VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the rasterizer is the product and its hot loops must be optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: the same source line must round the same way in every build of
# every stage, so floating-point contraction into FMA is off everywhere.
# -fno-trapping-math and -fno-math-errno change no value (IEEE results are
# the same; only the exception flags and errno, which nothing reads, may
# differ): without them the compiler will not vectorise floor, sqrt and the
# selects of the shaders' loops (raster/simd_dispatch.h).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-trapping-math -fno-math-errno)
# The AVX-512 clones of the hot loops (raster/simd_dispatch.h) in 512-bit
# vectors: GCC's generic tuning would keep them at 256 bits, which gained 1 to
# 4 % (README); in 512 zdm2's camera pass went from 31.1 to 28.9 ms. Only code
# built for AVX-512 is affected; the other clones and the baseline are not.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-mprefer-vector-width=512)
endif()

find_package(glm REQUIRED)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake config of OpenImageIO
# names /usr/include/opencv4 as an include folder without depending on
# OpenCV, which breaks the generate step on a machine without it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(embree 3 REQUIRED)

# Sanitizers for every target (tools/sanitize.sh): e.g. "address;undefined".
set(SHADOWLAB_SANITIZE "" CACHE STRING "sanitizers to build with, e.g. address;undefined")
if(SHADOWLAB_SANITIZE)
  list(JOIN SHADOWLAB_SANITIZE "," sanitizers)
  add_compile_options(-fsanitize=${sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${sanitizers})
endif()

# One library per folder; dependencies point one way:
# raster <- pipeline <- techniques <- tools.
add_subdirectory(raster)
add_subdirectory(pipeline)
add_subdirectory(techniques)
add_subdirectory(tools)

# libFuzzer targets (tools/fuzz.sh), clang only.
option(SHADOWLAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(SHADOWLAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

option(SHADOWLAB_TESTS "Build the test suite" ON)
if(SHADOWLAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
