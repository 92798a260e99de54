#pragma once
// Harm as pure functions over one parameter struct (STYLE.md: the TUM ethical trajectory
// planner's layout): masses by object type, the delta-v of each party of a collision, and the
// probability of a serious injury (MAIS 3+) from it. docs/emergency.md has the formulas, the
// coefficients and their sources, and a worked example; test/behaviors/harm_test.cpp redoes it.

#include <utility>

#include "arbiter/behaviors/environment.hpp"

namespace arbiter::behaviors {

struct HarmParameters {
  // Protected road users (car occupants): P(MAIS3+) = 1 / (1 + exp(-(c0 + c1 dv + c_area))),
  // dv in m/s, with the coefficients the TUM ethical trajectory planner publishes (Geisslinger et
  // al., Nature Machine Intelligence 2023, risk parameters of its logistic-regression model);
  // front impacts are the reference area.
  double constant = -4.457;
  double slope = 0.177;  ///< per m/s of delta-v
  double sideArea = 0.244;
  double rearArea = -0.431;
  // Unprotected road users (pedestrians, cyclists, motorcyclists): 1 / (1 + exp(c0 - c1 dv)).
  double vulnerableConstant = 3.164;
  double vulnerableSlope = 0.288;  ///< per m/s
  // Masses, kg. Cars: from the footprint area A = length x width (m^2) with the fit the same
  // planner uses, m = -1333.5 + 526.9 A^0.8 (1,475 kg for 4.5 x 1.8 m, 1,754 kg for 4.8 x 1.9 m).
  // The others are ours: a two-axle rigid truck of medium load, a 12 m city bus with passengers,
  // a mid-size motorcycle with rider, a bicycle with rider, an adult pedestrian.
  double truckMass = 12000.0;
  double busMass = 13000.0;
  double motorcycleMass = 250.0;
  double bicycleMass = 90.0;
  double pedestrianMass = 75.0;
  double minimumCarMass = 600.0;  ///< the fit goes negative below about 3.5 m^2
  /// Static objects larger than a car (barriers, construction sites) do not give way: they take
  /// this mass and have no one to harm. Static ones of car size are parked cars (car mass, no
  /// occupants).
  double fixedObstacleMass = 1.0e5;
  // Whose harm counts, and how much (the default: equal weights, both harms summed).
  double egoWeight = 1.0;
  double otherWeight = 1.0;
  /// Leaving the drivable area: the harm of a frontal impact at the speed of departure, times
  /// this probability that the departure ends in an impact (a modelling assumption of ours).
  double roadDepartureImpactProbability = 0.5;
};

enum class ImpactArea { Front, Side, Rear };

/// The mass of an object, kg (its own when set, else the default of its type).
double objectMass(const Object& object, const HarmParameters& params);
/// The mass of a passenger car from its footprint (the fit above, at least minimumCarMass).
double carMass(double length, double width, const HarmParameters& params);
/// Who is harmed by a collision with this object: pedestrians, cyclists and motorcyclists are
/// unprotected; static objects have no one to harm.
bool unprotected(ObjectType type);
bool harmless(const Object& object, const HarmParameters& params);

/// The closing speed of two parties from their speeds and the angle pdof between the first
/// party's velocity and the reverse of the second's: sqrt(v1^2 + v2^2 + 2 v1 v2 cos(pdof))
/// (head-on: pdof = 0, v1 + v2; same direction: pdof = pi, |v1 - v2|).
double closingSpeed(double v1, double v2, double pdof);
/// Each party's delta-v in a fully plastic collision: its share of the closing speed by the
/// other's mass fraction, {dv1, dv2} = {m2, m1} / (m1 + m2) * closing.
std::pair<double, double> deltaV(double closing, double m1, double m2);
/// The area of a vehicle hit by something in direction `bearing` (rad, in the vehicle's frame:
/// 0 ahead): front within 45 degrees of ahead, rear within 45 degrees of behind, else side.
ImpactArea impactArea(double bearing);
/// P(MAIS 3+) of a protected occupant at delta-v (m/s) in that area.
double injuryProbability(double deltaV, ImpactArea area, const HarmParameters& params);
/// P(MAIS 3+) of an unprotected road user at delta-v (m/s).
double vulnerableInjuryProbability(double deltaV, const HarmParameters& params);

}  // namespace arbiter::behaviors
