#include "osm_document.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace arbiter::simulation::detail {

namespace {

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '\'': out += "&apos;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void writeTags(std::ostringstream& out, const Tags& tags) {
  for (const auto& [k, v] : tags) out << "    <tag k='" << escape(k) << "' v='" << escape(v) << "' />\n";
}

const char* typeName(OsmMember::Type type) {
  switch (type) {
    case OsmMember::Type::Node: return "node";
    case OsmMember::Type::Way: return "way";
    case OsmMember::Type::Relation: return "relation";
  }
  return "way";
}

}  // namespace

Id OsmDocument::node(Point2 position, Tags tags) {
  const Id id = next_++;
  index_.emplace_back(0, nodes_.size());
  nodes_.push_back({id, position, std::move(tags)});
  return id;
}

Id OsmDocument::way(std::vector<Id> nodes, Tags tags) {
  if (nodes.size() < 2) throw std::logic_error("town: a way needs at least two nodes");
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i] == nodes[i - 1]) throw std::logic_error("town: a way repeats a node");
  }
  const Id id = next_++;
  index_.emplace_back(1, ways_.size());
  ways_.push_back({id, std::move(nodes), std::move(tags)});
  return id;
}

Id OsmDocument::relation(std::vector<OsmMember> members, Tags tags) {
  const Id id = next_++;
  index_.emplace_back(2, relations_.size());
  relations_.push_back({id, std::move(members), std::move(tags)});
  return id;
}

void OsmDocument::addMember(Id relation, OsmMember member) {
  const auto& [kind, i] = index_.at(static_cast<std::size_t>(relation - firstId_));
  if (kind != 2) throw std::logic_error("town: element " + std::to_string(relation) + " is not a relation");
  relations_[i].members.push_back(std::move(member));
}

Tags* OsmDocument::tagsOf(Id element) {
  const auto& [kind, i] = index_.at(static_cast<std::size_t>(element - firstId_));
  if (kind == 0) return &nodes_[i].tags;
  if (kind == 1) return &ways_[i].tags;
  return &relations_[i].tags;
}

const Tags* OsmDocument::tagsOf(Id element) const { return const_cast<OsmDocument*>(this)->tagsOf(element); }

void OsmDocument::setTag(Id element, const std::string& key, const std::string& value) {
  Tags& tags = *tagsOf(element);
  for (auto& [k, v] : tags) {
    if (k == key) {
      v = value;
      return;
    }
  }
  tags.emplace_back(key, value);
}

std::string OsmDocument::tag(Id element, const std::string& key) const {
  for (const auto& [k, v] : *tagsOf(element)) {
    if (k == key) return v;
  }
  return {};
}

Point2 OsmDocument::position(Id node) const {
  const auto& [kind, i] = index_.at(static_cast<std::size_t>(node - firstId_));
  if (kind != 0) throw std::logic_error("town: element " + std::to_string(node) + " is not a node");
  return nodes_[i].position;
}

const std::vector<Id>& OsmDocument::wayNodes(Id way) const {
  const auto& [kind, i] = index_.at(static_cast<std::size_t>(way - firstId_));
  if (kind != 1) throw std::logic_error("town: element " + std::to_string(way) + " is not a way");
  return ways_[i].nodes;
}

std::vector<Point2> OsmDocument::wayPoints(Id way) const {
  std::vector<Point2> points;
  for (const Id n : wayNodes(way)) points.push_back(position(n));
  return points;
}

std::string OsmDocument::xml(const geometry::Projector& projector, const std::string& generator) const {
  std::ostringstream out;
  out << "<?xml version='1.0' encoding='UTF-8'?>\n";
  out << "<osm version='0.6' upload='false' generator='" << escape(generator) << "'>\n";
  char coordinates[96];
  for (const Node& n : nodes_) {
    const geometry::GeoPoint g = projector.reverse(n.position);
    std::snprintf(coordinates, sizeof coordinates, "lat='%.10f' lon='%.10f'", g.lat, g.lon);
    out << "  <node id='" << n.id << "' visible='true' version='1' " << coordinates;
    if (n.tags.empty()) {
      out << " />\n";
    } else {
      out << ">\n";
      writeTags(out, n.tags);
      out << "  </node>\n";
    }
  }
  for (const Way& w : ways_) {
    out << "  <way id='" << w.id << "' visible='true' version='1'>\n";
    for (const Id n : w.nodes) out << "    <nd ref='" << n << "' />\n";
    writeTags(out, w.tags);
    out << "  </way>\n";
  }
  for (const Relation& r : relations_) {
    out << "  <relation id='" << r.id << "' visible='true' version='1'>\n";
    for (const OsmMember& m : r.members) {
      out << "    <member type='" << typeName(m.type) << "' ref='" << m.ref << "' role='" << escape(m.role) << "' />\n";
    }
    writeTags(out, r.tags);
    out << "  </relation>\n";
  }
  out << "</osm>\n";
  return out.str();
}

}  // namespace arbiter::simulation::detail
