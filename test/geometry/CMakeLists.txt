arbiter_test(geometry_tests
  SOURCES loader_test.cpp routing_test.cpp
  LIBRARIES arbiter::geometry)
