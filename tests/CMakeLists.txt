find_package(GTest REQUIRED)
include(GoogleTest)

# The test suites, one per layer.
foreach(suite raster pipeline techniques truth tools report hostile)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
