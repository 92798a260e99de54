#pragma once
// Map projection from WGS84 latitude/longitude to local metres. As in Lanelet2, the projector is
// passed to the loader explicitly: UtmProjector projects into the UTM zone of its origin and
// subtracts the origin, so coordinates stay small (Lanelet2's examples use lat 49, lon 8.4).

#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

struct GeoPoint {
  double lat = 0.0;  ///< degrees
  double lon = 0.0;  ///< degrees
};

/// Origin used by Lanelet2's examples for mapping_example.osm (Karlsruhe, UTM zone 32N).
inline constexpr GeoPoint kLanelet2ExampleOrigin{49.0, 8.4};

class Projector {
 public:
  virtual ~Projector() = default;
  virtual Point2 forward(GeoPoint geo) const = 0;
  virtual GeoPoint reverse(Point2 local) const = 0;
};

class UtmProjector final : public Projector {
 public:
  /// Throws std::invalid_argument for an origin outside the UTM latitude band (|lat| > 84).
  explicit UtmProjector(GeoPoint origin = kLanelet2ExampleOrigin);
  Point2 forward(GeoPoint geo) const override;
  GeoPoint reverse(Point2 local) const override;
  GeoPoint origin() const { return origin_; }
  int zone() const { return zone_; }

 private:
  GeoPoint origin_;
  int zone_ = 0;
  bool north_ = true;
  Point2 offset_;  ///< UTM coordinates of the origin
};

}  // namespace arbiter::geometry
