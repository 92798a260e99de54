#pragma once
// Vehicle traffic rules shared by the loaders (private): which lanelets cars may use, default
// speed limits and line crossing permissions, following Lanelet2's German vehicle rules.

#include <cctype>
#include <optional>
#include <string>
#include <string_view>

#include "arbiter/geometry/map.hpp"

namespace arbiter::geometry::detail {

/// Lanelet2 lanelet subtypes passable by cars.
inline bool lanelet2VehicleAccess(std::string_view subtype) {
  return subtype == "road" || subtype == "highway" || subtype == "play_street";
}

/// Lanelet2 one_way default when the tag is absent: vehicle lanes are one-way, pedestrian ones not.
inline bool lanelet2DefaultOneWay(std::string_view subtype) {
  return !(subtype == "walkway" || subtype == "crosswalk" || subtype == "stairs");
}

/// German rules as Lanelet2 reads them: 130 km/h advisory on highways, 50 urban, 100 outside.
inline std::optional<double> lanelet2DefaultSpeedLimit(std::string_view subtype,
                                                       std::string_view location) {
  if (subtype == "highway") return 130.0 / 3.6;
  if (subtype == "play_street") return 7.0 / 3.6;
  if (location == "urban") return 50.0 / 3.6;
  if (location == "nonurban") return 100.0 / 3.6;
  return std::nullopt;
}

/// Lane markings: dashed may be crossed both ways, dashed_solid from its (dashed) left side,
/// solid_dashed from its right side; everything else (solid, virtual, curbs...) never.
inline Crossing lanelet2Crossing(std::string_view type, std::string_view subtype) {
  if (type != "line_thin" && type != "line_thick") return Crossing::None;
  if (subtype == "dashed") return Crossing::Both;
  if (subtype == "dashed_solid") return Crossing::FromLeft;
  if (subtype == "solid_dashed") return Crossing::FromRight;
  return Crossing::None;
}

/// Speed like "50", "50 km/h", "30 mph" or "13.9 m/s" -> m/s.
std::optional<double> parseSpeed(std::string_view text);
/// Speed of a German speed sign id (de274-30, de274.1, de310, ...) -> m/s; nullopt otherwise.
std::optional<double> signSpeed(std::string_view sign);

/// What a traffic sign means for right of way at the next intersection or merge.
enum class SignMeaning { None, Priority, Yield, Stop, AllWayStop };

/// Right-of-way signs of the catalogues CommonRoad and Lanelet2 maps use: Germany (205 yield,
/// 206 stop, 301 priority at the next intersection, 306 priority road; CommonRoad writes them
/// bare or as DEU205, Lanelet2 as de205) and the USA (R1-1 stop, R1-2 yield, R1-3P all-way
/// plaque).
inline SignMeaning signMeaning(std::string_view sign) {
  std::string s(sign);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* prefix : {"deu", "zam", "de"}) {
    if (s.rfind(prefix, 0) == 0) {
      s.erase(0, std::string_view(prefix).size());
      break;
    }
  }
  if (s == "205") return SignMeaning::Yield;
  if (s == "206") return SignMeaning::Stop;
  if (s == "301" || s == "306") return SignMeaning::Priority;
  if (s == "r1-1") return SignMeaning::Stop;
  if (s == "r1-2") return SignMeaning::Yield;
  if (s == "r1-3p" || s == "r1-3") return SignMeaning::AllWayStop;
  return SignMeaning::None;
}

}  // namespace arbiter::geometry::detail
