#include "arbiter/behaviors/harm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arbiter::behaviors {

double carMass(double length, double width, const HarmParameters& p) {
  const double area = std::max(0.0, length) * std::max(0.0, width);
  return std::max(p.minimumCarMass, -1333.5 + 526.9 * std::pow(area, 0.8));
}

namespace {
bool carSized(const Object& o) { return o.length <= 6.5 && o.width <= 2.6; }
}  // namespace

double objectMass(const Object& o, const HarmParameters& p) {
  if (o.mass > 0.0 && std::isfinite(o.mass)) return o.mass;
  switch (o.type) {
    case ObjectType::Car: return carMass(o.length, o.width, p);
    case ObjectType::Truck: return p.truckMass;
    case ObjectType::Bus: return p.busMass;
    case ObjectType::Motorcycle: return p.motorcycleMass;
    case ObjectType::Bicycle: return p.bicycleMass;
    case ObjectType::Pedestrian: return p.pedestrianMass;
    case ObjectType::Static: return carSized(o) ? carMass(o.length, o.width, p) : p.fixedObstacleMass;
  }
  return p.fixedObstacleMass;
}

bool unprotected(ObjectType type) {
  return type == ObjectType::Pedestrian || type == ObjectType::Bicycle || type == ObjectType::Motorcycle;
}

bool harmless(const Object& o, const HarmParameters&) { return o.type == ObjectType::Static; }

double closingSpeed(double v1, double v2, double pdof) {
  const double sq = v1 * v1 + v2 * v2 + 2.0 * v1 * v2 * std::cos(pdof);
  return std::sqrt(std::max(0.0, sq));
}

std::pair<double, double> deltaV(double closing, double m1, double m2) {
  const double total = m1 + m2;
  if (!(total > 0.0)) return {0.0, 0.0};
  return {closing * m2 / total, closing * m1 / total};
}

ImpactArea impactArea(double bearing) {
  const double a = std::abs(std::remainder(bearing, 2.0 * std::numbers::pi));
  if (a <= std::numbers::pi / 4.0) return ImpactArea::Front;
  if (a >= 3.0 * std::numbers::pi / 4.0) return ImpactArea::Rear;
  return ImpactArea::Side;
}

double injuryProbability(double dv, ImpactArea area, const HarmParameters& p) {
  const double areaTerm = area == ImpactArea::Side ? p.sideArea : area == ImpactArea::Rear ? p.rearArea : 0.0;
  return 1.0 / (1.0 + std::exp(-(p.constant + p.slope * std::max(0.0, dv) + areaTerm)));
}

double vulnerableInjuryProbability(double dv, const HarmParameters& p) {
  return 1.0 / (1.0 + std::exp(p.vulnerableConstant - p.vulnerableSlope * std::max(0.0, dv)));
}

}  // namespace arbiter::behaviors
