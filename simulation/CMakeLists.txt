# simulation: the closed loop (ego vehicle model and controller, perception and prediction,
# traffic, the loop itself, recording) and the embedded town map generator (DESIGN.md:
# behaviors <- simulation <- tools).
arbiter_module(simulation SOURCES
  src/osm_document.cpp
  src/town_builder.cpp
  src/town.cpp)
target_link_libraries(arbiter_simulation PUBLIC arbiter::behaviors arbiter::verification arbiter::geometry)
