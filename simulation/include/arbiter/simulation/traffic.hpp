#pragma once
// Traffic: vehicles driving the lanes with IDM and changing lanes with MOBIL (idm.hpp), choosing
// their way at junctions at random (seeded), keeping the right of way of the map (right_of_way
// elements, traffic lights, right before left where the map says nothing), stopping for
// pedestrians on crosswalks and reacting to the ego; pedestrians crossing at crosswalks; the
// traffic lights' phases; scripted and recorded objects (scenario.hpp) taken as obstacles.
// Works on any map: the town, the Lanelet2 example map, CommonRoad scenarios.
//
// Traffic lights run split phases per junction (one approach green at a time, then one
// pedestrian phase with every approach red), so no two streams with a green light cross; the
// junction's cycle is green 10 s, amber 3 s, all red 1 s per approach (red-amber shown in the
// last second before green, as in Germany) and 8 s for pedestrians.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/simulation/idm.hpp"
#include "arbiter/simulation/prediction.hpp"

namespace arbiter::simulation {

struct SignalTiming {
  double green = 10.0;      ///< s per approach
  double amber = 3.0;       ///< s (German practice at 50 km/h: 3 s)
  double allRed = 1.0;      ///< s between approaches
  double redAmber = 1.0;    ///< s of red-amber before green (part of the previous all red)
  double pedestrian = 8.0;  ///< s of the pedestrian phase (every vehicle approach red)
};

struct TrafficParameters {
  int vehicles = 24;
  int pedestrians = 8;
  IdmParameters idm;
  MobilParameters mobil;
  /// Each driver's desired speed is the limit times a factor uniform in [1 - spread, 1 + spread].
  double speedFactorSpread = 0.1;
  /// m/s^2: traffic slows for curves to sqrt(a_lat / kappa) (the corridor planner's comfort value).
  double comfortLateralAcceleration = 2.0;
  double laneChangeDuration = 3.0;  ///< s; Toledo and Zohar (2007) measured 4.6 s on average
  double mobilInterval = 1.0;       ///< s between a driver's lane-change considerations
  /// s: a driver that must yield waits for a gap of this much to the next vehicle with right of
  /// way (the Highway Capacity Manual's critical gaps are 6.2-7.1 s; drivers in simulations of
  /// urban grids accept less, and every yielding driver also keeps clear of occupied zones).
  double acceptedGap = 4.0;
  double lookAhead = 120.0;         ///< m of route each driver keeps planned
  double spawnDistance = 100.0;     ///< m: new vehicles appear at least this far from the ego
  double truckShare = 0.1;
  double straightWeight = 3.0;      ///< relative weight of going straight at a junction (turns: 1)
  double pedestrianSpeed = 1.3;     ///< m/s (mean walking speed of adults, about 1.3 m/s)
  double pedestrianSpeedSpread = 0.2;
  SignalTiming signals;
};

/// What the traffic knows of the ego each step, so that it reacts to it.
struct EgoView {
  Pose2 pose;
  double speed = 0.0;
  double length = 4.8;
  double width = 1.9;
  /// The ego's route from its lanelet on (for junction conflicts): which lanelets it will enter.
  std::vector<geometry::LaneletRef> ahead;
};

/// A recorded road user that drives reactively (`arbiter commonroad --reactive`): it appears at
/// its recorded initial state, follows its recorded lanelets with IDM (and MOBIL), reacts to the
/// ego and to the others, and leaves at the end of its lanelets instead of reappearing elsewhere.
struct RecordedVehicle {
  ObjectState initial;                       ///< id, type, size, pose (centre), speed
  double appearAt = 0.0;                     ///< s of simulation time
  std::vector<geometry::LaneletRef> lanes;   ///< the lanelets its recording passes, in order
};

class Traffic {
 public:
  Traffic(std::shared_ptr<const behaviors::DrivingMap> map, TrafficParameters params, std::uint64_t seed);
  ~Traffic();
  Traffic(const Traffic&) = delete;
  Traffic& operator=(const Traffic&) = delete;

  /// Places the vehicles and pedestrians (away from the ego and from its way ahead).
  void populate(const EgoView& ego);
  /// Adds a recorded vehicle as a reactive agent. One that is on no drivable lanelet (or whose
  /// lanelet is unknown to the traffic's network) is refused: false.
  bool addRecorded(const RecordedVehicle& vehicle);
  /// Objects that are not traffic (scripted, recorded) for this step: traffic treats them as
  /// obstacles and reports them among objects().
  void setExternal(std::vector<ObjectState> external);
  /// Advances to time + dt.
  void step(double time, double dt, const EgoView& ego);

  /// Every road user as ground truth (vehicles, pedestrians, external objects), ids stable.
  std::vector<ObjectState> objects() const;
  /// The state of every traffic light: one entry per traffic_light element and one per light
  /// way it refers to (the behaviors may ask for either id).
  std::vector<behaviors::TrafficLightState> lights(double time) const;
  behaviors::SignalColor color(geometry::Id trafficLightElement, double time) const;

  /// The stop line of each traffic light and the lanelets that end at it (for the ego's
  /// red-light check).
  struct SignalLine {
    geometry::Id element = 0;
    geometry::Polyline line;
    std::vector<geometry::Id> approaches;
  };
  const std::vector<SignalLine>& signalLines() const;

  std::size_t vehicleCount() const;
  std::size_t pedestrianCount() const;
  const TrafficParameters& parameters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arbiter::simulation
