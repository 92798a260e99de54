# behaviors: the environment model, the driving behaviors of PAPER.md, their costs and verifier,
# and the paper's graphs built from them. OMPL stays inside planners (parking paths).
arbiter_module(behaviors SOURCES
  src/environment.cpp
  src/situation.cpp
  src/traffic_context.cpp
  src/costs.cpp
  src/corridor_planning.cpp
  src/lane_tools.cpp
  src/driving_behavior.cpp
  src/lane_behaviors.cpp
  src/merge_behaviors.cpp
  src/intersection.cpp
  src/highway_behaviors.cpp
  src/parking_behaviors.cpp
  src/safe_stop.cpp
  src/emergency.cpp
  src/harm.cpp
  src/damage.cpp
  src/verifier.cpp
  src/graphs.cpp)
target_link_libraries(arbiter_behaviors PUBLIC arbiter::arbitration arbiter::geometry arbiter::planners)
