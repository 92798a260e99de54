#pragma once
// First loading stage for Lanelet2 maps: the raw OSM model (nodes, ways, relations with their
// tags), read with pugixml and checked only for what OSM itself requires (well-formed XML,
// numeric ids and coordinates, no duplicate ids). Elements marked action='delete' (JOSM edits)
// are skipped, as Lanelet2 does. lanelet2.hpp turns this into the semantic map.

#include <cstddef>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/map.hpp"

namespace arbiter::geometry::osm {

struct Node {
  Id id = 0;
  double lat = 0.0;
  double lon = 0.0;
  Attributes tags;
};

struct Way {
  Id id = 0;
  std::vector<Id> nodes;
  Attributes tags;
};

struct Member {
  enum class Type { Node, Way, Relation };
  Type type = Type::Way;
  Id ref = 0;
  std::string role;
};

struct Relation {
  Id id = 0;
  std::vector<Member> members;
  Attributes tags;
};

struct File {
  std::string path;
  std::unordered_map<Id, Node> nodes;
  std::unordered_map<Id, Way> ways;
  std::unordered_map<Id, Relation> relations;
  std::vector<Id> relationOrder;  ///< file order, so that errors are reported in file order
  std::vector<Id> wayOrder;
  std::size_t deleted = 0;        ///< elements skipped because of action='delete'
};

/// Parses an OSM XML file. Problems are appended to issues; elements with errors are left out.
File parse(const std::filesystem::path& path, std::vector<LoadIssue>& issues);
/// Same, from a string in memory (file is the name used in messages).
File parseString(const std::string& xml, const std::string& file, std::vector<LoadIssue>& issues);

}  // namespace arbiter::geometry::osm
