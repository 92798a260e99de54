# geometry: lanelet map model, Lanelet2 OSM and CommonRoad XML loaders, projection, routing,
# corridors, polygons (CGAL) and collision checks (FCL).

# Eigen3 first: FCL's dependency lookup would otherwise pick up CGAL's FindEigen3 module, which
# defines no Eigen3::Eigen (PITFALLS.md).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(pugixml REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)

arbiter_module(geometry SOURCES
  src/polyline.cpp
  src/map.cpp
  src/errors.cpp
  src/osm.cpp
  src/projection.cpp
  src/lanelet2_loader.cpp
  src/lanelet_cleaning.cpp
  src/commonroad_loader.cpp
  src/goal.cpp
  src/load.cpp
  src/routing.cpp
  src/corridor.cpp
  src/collision.cpp
  src/route_query.cpp
  src/traffic_rules.cpp
  src/svg.cpp)

# CGAL in one object library of its own: CGAL::CGAL adds -frounding-math and CGAL_USE_GMPXX to
# whatever links it, so only this translation unit gets them. LGPL packages only (kernel,
# Polygon_2, 2-D predicates); test/geometry checks the licence of every CGAL header we include.
add_library(arbiter_geometry_cgal OBJECT src/locator.cpp)
target_include_directories(arbiter_geometry_cgal PRIVATE include)
target_compile_features(arbiter_geometry_cgal PRIVATE cxx_std_20)
set_target_properties(arbiter_geometry_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(arbiter_geometry_cgal PRIVATE CGAL::CGAL)
arbiter_warnings(arbiter_geometry_cgal)
# GCC 12 warns falsely (-Wmaybe-uninitialized) inside CGAL's Polygon_2 in C++20.
target_compile_options(arbiter_geometry_cgal PRIVATE -Wno-maybe-uninitialized)
target_sources(arbiter_geometry PRIVATE $<TARGET_OBJECTS:arbiter_geometry_cgal>)

# Every dependency stays PRIVATE: the public headers use only the standard library, so FCL's
# Eigen, the XML parser and GeographicLib do not spread to the planners and behaviors.
target_link_libraries(arbiter_geometry PRIVATE fcl pugixml::pugixml PkgConfig::GEOGRAPHICLIB
  Eigen3::Eigen $<LINK_ONLY:CGAL::CGAL>)
