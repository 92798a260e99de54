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
