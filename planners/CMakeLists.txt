# planners: corridor trajectory optimization (Ipopt), stop profiles, evasive trajectories.
# Ipopt stays PRIVATE and out of the public headers: its headers are not warning-clean under
# the project's flags, and users of arbiter::planners need nothing of it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

arbiter_module(planners SOURCES
  src/polyline.cpp
  src/reference_grid.cpp
  src/corridor_nlp.cpp
  src/corridor_planner.cpp
  src/trajectory_check.cpp
  src/stop_profiles.cpp
  src/evasive.cpp
  src/geometry_adapter.cpp
  src/scenarios.cpp)
# Include directories of an imported target are SYSTEM, so Ipopt's warnings do not trip -Werror.
# geometry provides the collision checks of EvadeObject (FCL stays inside geometry).
target_link_libraries(arbiter_planners PUBLIC Eigen3::Eigen arbiter::geometry PRIVATE PkgConfig::IPOPT)

# OMPL (parking paths) stays inside src/parking.cpp, included as SYSTEM: its headers are not clean
# under -Wconversion (PITFALLS.md). find_package(ompl) gives variables, not a target; OMPL links
# libboost_filesystem without depending on it, hence libboost-filesystem-dev in the package list.
find_package(ompl REQUIRED)
target_sources(arbiter_planners PRIVATE src/parking.cpp)
target_include_directories(arbiter_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(arbiter_planners PRIVATE ${OMPL_LIBRARIES})
