#pragma once
// Internal: an OSM document under construction (nodes in local metres, ways, relations with
// their tags), written as OSM XML with the nodes projected to WGS84 latitude/longitude. The
// town generator builds the embedded map with it; the result is read back by the same loader
// as any other Lanelet2 map.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/geometry/osm.hpp"
#include "arbiter/geometry/projection.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::simulation::detail {

using geometry::Id;
using geometry::Point2;
using Tags = std::vector<std::pair<std::string, std::string>>;

/// A relation member, as the OSM reader has it.
using OsmMember = geometry::osm::Member;

class OsmDocument {
 public:
  /// Element ids are unique across nodes, ways and relations and count up from `firstId`, in
  /// creation order, so the same build gives the same ids.
  explicit OsmDocument(Id firstId = 1) : next_(firstId) {}

  Id node(Point2 position, Tags tags = {});
  Id way(std::vector<Id> nodes, Tags tags);
  Id relation(std::vector<OsmMember> members, Tags tags);
  void addMember(Id relation, OsmMember member);
  void setTag(Id element, const std::string& key, const std::string& value);

  Point2 position(Id node) const;
  const std::vector<Id>& wayNodes(Id way) const;
  std::vector<Point2> wayPoints(Id way) const;
  std::string tag(Id element, const std::string& key) const;

  std::size_t nodeCount() const { return nodes_.size(); }
  std::size_t wayCount() const { return ways_.size(); }
  std::size_t relationCount() const { return relations_.size(); }

  /// OSM XML (version 0.6) with every node projected by `projector.reverse`; latitude and
  /// longitude have 10 decimals (about 0.01 mm), so a round trip moves a node by far less than
  /// a millimetre. `generator` goes into the root element.
  std::string xml(const geometry::Projector& projector, const std::string& generator) const;

 private:
  struct Node {
    Id id;
    Point2 position;
    Tags tags;
  };
  struct Way {
    Id id;
    std::vector<Id> nodes;
    Tags tags;
  };
  struct Relation {
    Id id;
    std::vector<OsmMember> members;
    Tags tags;
  };
  Tags* tagsOf(Id element);
  const Tags* tagsOf(Id element) const;

  Id next_;
  std::vector<Node> nodes_;
  std::vector<Way> ways_;
  std::vector<Relation> relations_;
  // Element id -> (kind 0 node / 1 way / 2 relation, index).
  std::vector<std::pair<int, std::size_t>> index_;
  Id firstId_ = next_;
};

}  // namespace arbiter::simulation::detail
