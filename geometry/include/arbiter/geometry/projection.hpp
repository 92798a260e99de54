#pragma once
// Map projection from WGS84 latitude/longitude to local metres (x east, y north). As in
// Lanelet2, the projector is passed to the loader explicitly, or chosen from the map itself:
//   - UtmProjector projects into the UTM zone of its origin and subtracts the origin, as
//     Lanelet2's UtmProjector does (its examples use lat 49, lon 8.4 for mapping_example.osm);
//   - LocalProjector is a transverse Mercator centred on its origin (scale 1 on the origin's
//     meridian), valid anywhere on earth, the poles included, within a few hundred kilometres
//     of the origin.
// lanelet2.hpp chooses one when the caller does not (LoadOptions::origin, ::projection).

#include <optional>
#include <string>

#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

struct GeoPoint {
  double lat = 0.0;  ///< degrees
  double lon = 0.0;  ///< degrees
};

/// Origin used by Lanelet2's examples for mapping_example.osm (Karlsruhe, UTM zone 32N).
inline constexpr GeoPoint kLanelet2ExampleOrigin{49.0, 8.4};

enum class ProjectionKind {
  Auto,                ///< UTM in the origin's zone where that is valid for the map, else TM
  Utm,                 ///< UtmProjector
  TransverseMercator,  ///< LocalProjector
};

/// Which projection a map was loaded with.
struct ProjectionInfo {
  ProjectionKind kind = ProjectionKind::Utm;
  GeoPoint origin;
  int utmZone = 0;    ///< UTM only
  bool north = true;  ///< UTM only: northern hemisphere zone
  /// "UTM zone 32N around lat 49, lon 8.4" or "transverse Mercator around lat 0, lon 0".
  std::string describe() const;
};

class Projector {
 public:
  virtual ~Projector() = default;
  virtual Point2 forward(GeoPoint geo) const = 0;
  virtual GeoPoint reverse(Point2 local) const = 0;
  /// What it is, for the projectors of this header; nullopt for others.
  virtual std::optional<ProjectionInfo> info() const { return std::nullopt; }
};

class UtmProjector final : public Projector {
 public:
  /// Throws std::invalid_argument for an origin outside the UTM latitude band (|lat| > 84).
  explicit UtmProjector(GeoPoint origin = kLanelet2ExampleOrigin);
  /// Throws (GeographicLib) for a point the origin's zone cannot take.
  Point2 forward(GeoPoint geo) const override;
  GeoPoint reverse(Point2 local) const override;
  std::optional<ProjectionInfo> info() const override;
  GeoPoint origin() const { return origin_; }
  int zone() const { return zone_; }
  bool north() const { return north_; }
  /// Longitude of the zone's central meridian (degrees).
  double centralMeridian() const { return -183.0 + 6.0 * zone_; }

 private:
  GeoPoint origin_;
  int zone_ = 0;
  bool north_ = true;
  Point2 offset_;  ///< UTM coordinates of the origin
};

class LocalProjector final : public Projector {
 public:
  /// Throws std::invalid_argument for an origin that is not a latitude/longitude.
  explicit LocalProjector(GeoPoint origin);
  Point2 forward(GeoPoint geo) const override;
  GeoPoint reverse(Point2 local) const override;
  std::optional<ProjectionInfo> info() const override;
  GeoPoint origin() const { return origin_; }

 private:
  GeoPoint origin_;
  double northing_ = 0.0;  ///< of the origin on the origin's meridian
};

}  // namespace arbiter::geometry
