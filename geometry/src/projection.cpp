#include "arbiter/geometry/projection.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace arbiter::geometry {

std::string ProjectionInfo::describe() const {
  std::ostringstream out;
  if (kind == ProjectionKind::Utm) out << "UTM zone " << utmZone << (north ? "N" : "S");
  else out << "transverse Mercator";
  out << " around lat " << origin.lat << ", lon " << origin.lon;
  return out.str();
}

UtmProjector::UtmProjector(GeoPoint origin) : origin_(origin) {
  if (!std::isfinite(origin.lat) || !std::isfinite(origin.lon) || std::abs(origin.lat) > 84.0 ||
      std::abs(origin.lon) > 180.0) {
    throw std::invalid_argument("UTM projector: origin lat " + std::to_string(origin.lat) +
                                ", lon " + std::to_string(origin.lon) +
                                " is outside the UTM band (|lat| <= 84)");
  }
  double gamma = 0.0;
  double k = 0.0;
  GeographicLib::UTMUPS::Forward(origin.lat, origin.lon, zone_, north_, offset_.x, offset_.y, gamma,
                                 k);
}

Point2 UtmProjector::forward(GeoPoint geo) const {
  int zone = 0;
  bool north = true;
  double x = 0.0;
  double y = 0.0;
  double gamma = 0.0;
  double k = 0.0;
  // Force the origin's zone so that a map crossing a zone border stays continuous.
  GeographicLib::UTMUPS::Forward(geo.lat, geo.lon, zone, north, x, y, gamma, k, zone_);
  // Points south of the equator in a northern-origin map get the false northing offset.
  if (north != north_) y += north_ ? -10'000'000.0 : 10'000'000.0;
  return {x - offset_.x, y - offset_.y};
}

GeoPoint UtmProjector::reverse(Point2 local) const {
  GeoPoint geo;
  double gamma = 0.0;
  double k = 0.0;
  GeographicLib::UTMUPS::Reverse(zone_, north_, local.x + offset_.x, local.y + offset_.y, geo.lat,
                                 geo.lon, gamma, k);
  return geo;
}

std::optional<ProjectionInfo> UtmProjector::info() const {
  return ProjectionInfo{ProjectionKind::Utm, origin_, zone_, north_};
}

namespace {
const GeographicLib::TransverseMercator& wgs84TransverseMercator() {
  // Scale 1 on the central meridian: true distances near the origin.
  static const GeographicLib::TransverseMercator tm(GeographicLib::Constants::WGS84_a(),
                                                    GeographicLib::Constants::WGS84_f(), 1.0);
  return tm;
}
}  // namespace

LocalProjector::LocalProjector(GeoPoint origin) : origin_(origin) {
  if (!std::isfinite(origin.lat) || !std::isfinite(origin.lon) || std::abs(origin.lat) > 90.0 ||
      std::abs(origin.lon) > 180.0) {
    throw std::invalid_argument("transverse Mercator projector: origin lat " + std::to_string(origin.lat) +
                                ", lon " + std::to_string(origin.lon) + " is not a latitude/longitude");
  }
  double x = 0.0;
  double gamma = 0.0;
  double k = 0.0;
  wgs84TransverseMercator().Forward(origin.lon, origin.lat, origin.lon, x, northing_, gamma, k);
}

Point2 LocalProjector::forward(GeoPoint geo) const {
  if (!std::isfinite(geo.lat) || !std::isfinite(geo.lon) || std::abs(geo.lat) > 90.0) {
    throw std::invalid_argument("latitude " + std::to_string(geo.lat) + " is not in [-90, 90]");
  }
  double x = 0.0;
  double y = 0.0;
  double gamma = 0.0;
  double k = 0.0;
  wgs84TransverseMercator().Forward(origin_.lon, geo.lat, geo.lon, x, y, gamma, k);
  return {x, y - northing_};
}

GeoPoint LocalProjector::reverse(Point2 local) const {
  GeoPoint geo;
  double gamma = 0.0;
  double k = 0.0;
  wgs84TransverseMercator().Reverse(origin_.lon, local.x, local.y + northing_, geo.lat, geo.lon, gamma, k);
  return geo;
}

std::optional<ProjectionInfo> LocalProjector::info() const {
  return ProjectionInfo{ProjectionKind::TransverseMercator, origin_, 0, true};
}

}  // namespace arbiter::geometry
