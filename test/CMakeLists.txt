find_package(GTest REQUIRED)
include(GoogleTest)

# One folder per module, mirroring the source tree. A folder is picked up once it exists.
foreach(dir IN LISTS ARBITER_MODULES ITEMS tools view)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(downstream)
add_subdirectory(fuzz)
