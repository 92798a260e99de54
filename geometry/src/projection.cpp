#include "arbiter/geometry/projection.hpp"

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace arbiter::geometry {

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

}  // namespace arbiter::geometry
