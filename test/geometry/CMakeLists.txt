arbiter_test(geometry_tests
  SOURCES loader_test.cpp
  LIBRARIES arbiter::geometry)
