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
  src/commonroad_loader.cpp
  src/load.cpp)


# Every dependency stays PRIVATE: the public headers use only the standard library, so CGAL's
# -frounding-math, FCL's Eigen and the XML parser do not spread to the planners and behaviors.
target_link_libraries(arbiter_geometry PRIVATE CGAL::CGAL fcl pugixml::pugixml
  PkgConfig::GEOGRAPHICLIB Eigen3::Eigen)

# GCC 12 warns falsely (-Wmaybe-uninitialized) inside CGAL's Polygon_2 in C++20; silence it in
# the one file that includes CGAL, not project-wide.
