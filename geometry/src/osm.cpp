#include "arbiter/geometry/osm.hpp"

#include <fstream>
#include <sstream>

#include "xml_util.hpp"

namespace arbiter::geometry::osm {

namespace {

using detail::parseNumber;

struct Parser {
  const std::string& file;
  std::vector<LoadIssue>& issues;
  const std::string& text;

  void error(const std::string& element, std::optional<Id> id, std::string message,
             const pugi::xml_node& node) {
    issues.push_back({LoadIssue::Severity::Error, file, element, id, std::move(message),
                      lineOf(node)});
  }
  std::optional<long> lineOf(const pugi::xml_node& node) const {
    if (node.offset_debug() < 0) return std::nullopt;
    return detail::lineOfOffset(text.data(), text.size(), node.offset_debug());
  }

  std::optional<Id> id(const pugi::xml_node& node, const char* element) {
    const pugi::xml_attribute attr = node.attribute("id");
    if (!attr) {
      error(element, std::nullopt, "has no id attribute", node);
      return std::nullopt;
    }
    const auto value = parseNumber<Id>(attr.value());
    if (!value) {
      error(element, std::nullopt, std::string("id '") + attr.value() + "' is not a 64-bit integer",
            node);
    }
    return value;
  }

  Attributes tags(const pugi::xml_node& node, const char* element, Id elementId) {
    Attributes out;
    for (const pugi::xml_node tag : node.children("tag")) {
      const pugi::xml_attribute k = tag.attribute("k");
      if (!k) {
        error(element, elementId, "has a tag without key", tag);
        continue;
      }
      out[k.value()] = tag.attribute("v").value();
    }
    return out;
  }
};

bool isDeleted(const pugi::xml_node& node) {
  return std::string_view(node.attribute("action").value()) == "delete";
}

}  // namespace

File parseString(const std::string& xml, const std::string& path, std::vector<LoadIssue>& issues) {
  File file;
  file.path = path;
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed) {
    issues.push_back({LoadIssue::Severity::Error, path, "", std::nullopt,
                      std::string("not well-formed XML: ") + parsed.description(),
                      detail::lineOfOffset(xml.data(), xml.size(), parsed.offset)});
    return file;
  }
  const pugi::xml_node root = doc.child("osm");
  if (!root) {
    issues.push_back({LoadIssue::Severity::Error, path, "", std::nullopt,
                      std::string("root element is <") + doc.first_child().name() +
                          ">, expected <osm>",
                      std::nullopt});
    return file;
  }
  Parser p{path, issues, xml};

  for (const pugi::xml_node node : root.children("node")) {
    if (isDeleted(node)) {
      ++file.deleted;
      continue;
    }
    const auto id = p.id(node, "node");
    if (!id) continue;
    const auto lat = parseNumber<double>(node.attribute("lat").value());
    const auto lon = parseNumber<double>(node.attribute("lon").value());
    if (!lat || !lon || std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) {
      p.error("node", *id,
              std::string("invalid coordinates lat='") + node.attribute("lat").value() +
                  "' lon='" + node.attribute("lon").value() + "'",
              node);
      continue;
    }
    Node n{*id, *lat, *lon, p.tags(node, "node", *id)};
    if (!file.nodes.emplace(*id, std::move(n)).second) p.error("node", *id, "duplicate id", node);
  }

  for (const pugi::xml_node way : root.children("way")) {
    if (isDeleted(way)) {
      ++file.deleted;
      continue;
    }
    const auto id = p.id(way, "way");
    if (!id) continue;
    Way w{*id, {}, p.tags(way, "way", *id)};
    bool ok = true;
    for (const pugi::xml_node nd : way.children("nd")) {
      const auto ref = parseNumber<Id>(nd.attribute("ref").value());
      if (!ref) {
        p.error("way", *id, std::string("node reference '") + nd.attribute("ref").value() +
                                "' is not an id", nd);
        ok = false;
        continue;
      }
      w.nodes.push_back(*ref);
    }
    if (!ok) continue;
    if (!file.ways.emplace(*id, std::move(w)).second) {
      p.error("way", *id, "duplicate id", way);
      continue;
    }
    file.wayOrder.push_back(*id);
  }

  for (const pugi::xml_node rel : root.children("relation")) {
    if (isDeleted(rel)) {
      ++file.deleted;
      continue;
    }
    const auto id = p.id(rel, "relation");
    if (!id) continue;
    Relation r{*id, {}, p.tags(rel, "relation", *id)};
    bool ok = true;
    for (const pugi::xml_node m : rel.children("member")) {
      Member member;
      const std::string_view type = m.attribute("type").value();
      if (type == "node") member.type = Member::Type::Node;
      else if (type == "way") member.type = Member::Type::Way;
      else if (type == "relation") member.type = Member::Type::Relation;
      else {
        p.error("relation", *id, "member of unknown type '" + std::string(type) + "'", m);
        ok = false;
        continue;
      }
      const auto ref = parseNumber<Id>(m.attribute("ref").value());
      if (!ref) {
        p.error("relation", *id,
                std::string("member reference '") + m.attribute("ref").value() + "' is not an id",
                m);
        ok = false;
        continue;
      }
      member.ref = *ref;
      member.role = m.attribute("role").value();
      r.members.push_back(std::move(member));
    }
    if (!ok) continue;
    if (!file.relations.emplace(*id, std::move(r)).second) {
      p.error("relation", *id, "duplicate id", rel);
      continue;
    }
    file.relationOrder.push_back(*id);
  }
  return file;
}

File parse(const std::filesystem::path& path, std::vector<LoadIssue>& issues) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    issues.push_back({LoadIssue::Severity::Error, path.string(), "", std::nullopt,
                      "cannot open the file", std::nullopt});
    return File{path.string(), {}, {}, {}, {}, {}, 0};
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parseString(buffer.str(), path.string(), issues);
}

}  // namespace arbiter::geometry::osm
