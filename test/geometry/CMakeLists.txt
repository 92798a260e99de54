arbiter_test(geometry_tests
  SOURCES loader_test.cpp routing_test.cpp collision_test.cpp
  LIBRARIES arbiter::geometry)

# Licence guard for CGAL (issue 6): run by scripts/test through ctest.
add_test(NAME geometry_cgal_licences
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cgal_licences.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
