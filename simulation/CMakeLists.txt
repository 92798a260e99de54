# simulation: the closed loop (ego vehicle model and controller, perception and prediction,
# traffic, scenarios, the loop itself, recording) and the embedded town map generator
# (DESIGN.md: behaviors <- simulation <- tools).
arbiter_module(simulation SOURCES
  src/osm_document.cpp
  src/town_builder.cpp
  src/town.cpp
  src/vehicle_model.cpp
  src/controller.cpp
  src/prediction.cpp
  src/idm.cpp
  src/traffic_network.cpp
  src/traffic.cpp
  src/scenario.cpp
  src/runtime_checks.cpp
  src/recording.cpp
  src/simulator.cpp
  src/drive.cpp
  src/commonroad_run.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(arbiter_simulation
  PUBLIC arbiter::behaviors arbiter::verification arbiter::geometry
  PRIVATE nlohmann_json::nlohmann_json)
