#pragma once
// The environment model: one const snapshot per tick, read by every behavior, cost estimator
// and verifier and written by none (STYLE.md: Autoware's PlannerData, Apollo's Frame). It is a
// plain value: a tick can be replayed from the snapshot alone.
//
// Units: metres, seconds, radians, m/s, m/s^2, in the map's local Cartesian frame (x east,
// y north after projection). Times are absolute (seconds on the caller's clock, the same clock
// the kernel's Graph::tick receives); predictions and trajectories carry absolute times too.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/traffic_rules.hpp"
#include "arbiter/geometry/types.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::behaviors {

using geometry::Id;
using geometry::LaneletRef;
using geometry::Point2;
using geometry::Pose2;

// ---------------------------------------------------------------------------------------------
// The map, with everything derived from it once: routing graph, lanelet locator, traffic rules.

/// The immutable map context shared by every snapshot of a drive. Build it once per map with
/// DrivingMap::create; snapshots hold it by shared pointer.
class DrivingMap {
 public:
  /// Takes the map; builds the routing graph, the locator (vehicle lanelets and areas) and the
  /// traffic-rule index. `source` names the map in messages (a file path, "town").
  static std::shared_ptr<const DrivingMap> create(geometry::LaneletMap map);

  const geometry::LaneletMap& map() const { return map_; }
  const geometry::RoutingGraph& routing() const { return routing_; }
  const geometry::LaneletLocator& locator() const { return locator_; }
  const geometry::TrafficRuleIndex& rules() const { return rules_; }

  DrivingMap(const DrivingMap&) = delete;
  DrivingMap& operator=(const DrivingMap&) = delete;

 private:
  explicit DrivingMap(geometry::LaneletMap map);
  // Declaration order is construction order: the map first, everything else refers to it.
  geometry::LaneletMap map_;
  geometry::RoutingGraph routing_;
  geometry::LaneletLocator locator_;
  geometry::TrafficRuleIndex rules_;
};

// ---------------------------------------------------------------------------------------------
// The ego vehicle.

/// Shape, limits and mass of the ego. The planners' parameters (shape, speed, acceleration,
/// jerk, curvature and lateral-acceleration limits) plus what the behaviors and the simulator
/// need on top. Defaults: a mid-size passenger car (4.8 x 1.9 m, wheelbase 2.8 m, 1,500 kg; the
/// outer dimensions of a VW Passat B8 are 4.77 x 1.83 m, wheelbase 2.79 m, kerb weight about
/// 1,450 kg).
struct Vehicle {
  planners::VehicleParameters limits;  ///< length 4.8, width 1.9, accel [-6, 2.5], jerk 4, curvature 0.2, ...
  double wheelbase = 2.8;              ///< m
  double maxSteeringAngle = 0.51;      ///< rad; atan(wheelbase * limits.maxCurvature)
  double maxSteeringRate = 0.6;        ///< rad/s at the wheels (about 2 steering-wheel turns in 3 s)
  double mass = 1500.0;                ///< kg, with occupants
  int occupants = 1;

  double length() const { return limits.length; }
  double width() const { return limits.width; }
  /// Minimum turning radius of the reference point, m.
  double minTurningRadius() const { return 1.0 / limits.maxCurvature; }
  geometry::VehicleShape shape() const { return {limits.length, limits.width}; }
};

/// Motion state of the ego at the snapshot's time; the pose is the centre of its footprint.
struct EgoState {
  Pose2 pose;
  double speed = 0.0;         ///< m/s along the heading; negative when reversing
  double acceleration = 0.0;  ///< m/s^2
  double curvature = 0.0;     ///< 1/m of the path driven
  double steeringAngle = 0.0; ///< rad at the wheels
};

// ---------------------------------------------------------------------------------------------
// Other road users.

enum class ObjectType : std::uint8_t { Car, Truck, Bus, Motorcycle, Bicycle, Pedestrian, Static };

std::string_view toString(ObjectType type);
/// Parses the names of toString and CommonRoad's obstacle types (car, truck, bus, motorcycle,
/// bicycle, pedestrian, parkedVehicle, constructionZone, ...); nullopt for an unknown name.
std::optional<ObjectType> objectTypeFromString(std::string_view name);
/// Pedestrians and cyclists: the vulnerable road users of the harm model.
bool isVulnerable(ObjectType type);

/// Position covariance of one predicted state, m^2 (symmetric 2x2: xx, xy, yy).
struct Covariance2 {
  double xx = 0.0;
  double xy = 0.0;
  double yy = 0.0;
};

/// An object as perceived: footprint, current state and one prediction. The prediction's first
/// state is the current state (at the snapshot's time); one state means "stands still".
struct Object {
  Id id = 0;
  ObjectType type = ObjectType::Car;
  double length = 4.5;  ///< m, along the heading
  double width = 1.8;   ///< m
  Pose2 pose;
  double speed = 0.0;         ///< m/s along the heading
  double acceleration = 0.0;  ///< m/s^2
  std::vector<geometry::TimedPose> prediction;  ///< absolute times, increasing
  std::vector<Covariance2> covariance;          ///< one per prediction state (may be empty: exact)
  /// Mass in kg, 0: take the default of its type (behaviors/harm.hpp).
  double mass = 0.0;

  geometry::OrientedBox footprint() const { return {pose.position, pose.yaw, length, width}; }
};

// ---------------------------------------------------------------------------------------------
// Traffic rules: what the map says (geometry::TrafficRuleIndex) plus the live state of signals.

enum class SignalColor : std::uint8_t { Unknown, Red, RedAmber, Amber, Green, Off };
std::string_view toString(SignalColor color);

/// The colour of the map's own signal program (CommonRoad cycles) in the behaviors' terms.
SignalColor fromMap(geometry::SignalColor color);

/// The current state of one traffic light (the id of the map's traffic light).
struct TrafficLightState {
  Id id = 0;
  SignalColor color = SignalColor::Unknown;
};

/// Where the ego should park: a pose, and the parking area it lies in when known.
struct ParkingGoal {
  Pose2 pose;
  std::optional<Id> area;
};

/// Who goes first where two lanelets conflict, seen from the ego's lanelet.
enum class Priority : std::uint8_t { Unknown, Ego, Other, Signal, AllWayStop };
std::string_view toString(Priority priority);

/// One rule along the ego's route ahead, at arc length `s` from the ego's position (s > 0 ahead,
/// negative: just passed) along the route's centre lines.
struct RuleAhead {
  enum class Kind : std::uint8_t { StopLine, TrafficLight, Crosswalk, Conflict, SpeedLimit };
  Kind kind = Kind::StopLine;
  double s = 0.0;
  double sEnd = 0.0;      ///< end of the zone (crosswalk, conflict area); = s for lines
  LaneletRef lanelet;     ///< the route lanelet it lies on
  Id element = 0;         ///< stop line / light / crosswalk / conflicting lanelet id
  /// Traffic lights and stop lines they guard: the light's state. Unknown when not a light.
  SignalColor color = SignalColor::Unknown;
  /// Stop lines: a full stop is required (stop sign, all-way stop) rather than yielding.
  bool mustStop = false;
  /// Conflicts: who has priority (from the map's rules, signals or the documented default).
  Priority priority = Priority::Unknown;
  LaneletRef other;       ///< conflicts: the conflicting lanelet
  double otherS = 0.0;    ///< conflicts: start of the zone on the other lanelet
  double otherSEnd = 0.0;
  double speedLimit = 0.0;  ///< SpeedLimit: the new limit from s on, m/s
};

/// What is known of the traffic rules at the ego's position: the speed limit here and the
/// rules ahead along the route, nearest first, within the look-ahead distance.
struct TrafficContext {
  double speedLimit = 0.0;  ///< m/s at the ego's position (0: unknown, off the map)
  std::vector<RuleAhead> ahead;
  double lookAhead = 0.0;   ///< m covered by `ahead`
};

// ---------------------------------------------------------------------------------------------
// The snapshot.

struct Environment {
  std::shared_ptr<const DrivingMap> map;
  std::shared_ptr<const geometry::Route> route;  ///< planned route (may be null: no route)
  double time = 0.0;                             ///< s
  EgoState ego;
  Vehicle vehicle;
  std::vector<Object> objects;
  std::optional<ParkingGoal> parkingGoal;
  std::vector<TrafficLightState> trafficLights;  ///< live signal states (absent: Unknown)
  /// The trajectory the ego executes now (the last decision's), absolute times; empty when
  /// unknown (the emergency behaviors then extrapolate the ego at constant speed along its lane).
  planners::Trajectory driving;

  // Derived by prepare(); behaviors read these instead of recomputing them per behavior.
  std::optional<LaneletRef> egoLanelet;  ///< the route lanelet (else any lanelet) under the ego, heading-aligned
  std::vector<geometry::PredictedObject> predicted;  ///< objects as the collision checker takes them
  TrafficContext rules;

  /// Derives egoLanelet, predicted and rules from the rest. Call it once after filling the
  /// snapshot (the simulator and the tests do); the behaviors assume it was called.
  void prepare(double ruleLookAhead = 150.0);

  /// The ego's footprint at its current pose.
  geometry::OrientedBox egoFootprint() const {
    return {ego.pose.position, ego.pose.yaw, vehicle.length(), vehicle.width()};
  }
  /// The planners' view of the ego's state.
  planners::EgoState plannerEgo() const;
  /// The live state of a traffic light: the snapshot's, else the map's fixed-time program at
  /// the snapshot's time (CommonRoad cycles), else Unknown.
  SignalColor signal(Id trafficLight) const;
  const Object* object(Id id) const;
};

}  // namespace arbiter::behaviors
