// JSON formats of the verification module: graph files, replay files, trace lines.
// See docs/graph-format.md; the schema is verification/schema/arbiter-graph.schema.json.

#include "arbiter/verification/format.hpp"

#include <array>
#include <deque>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

namespace arbiter::verification {

namespace {

using Json = nlohmann::ordered_json;

// ----- enum names -------------------------------------------------------------------------

constexpr std::array<std::pair<arb::NodeKind, const char*>, 5> kKinds{{
    {arb::NodeKind::Behavior, "behavior"},
    {arb::NodeKind::Priority, "priority"},
    {arb::NodeKind::Sequence, "sequence"},
    {arb::NodeKind::Random, "random"},
    {arb::NodeKind::Cost, "cost"},
}};
constexpr std::array<const char*, 4> kContractNames{"alwaysInvocable", "neverCommits", "trusted", "noThrow"};
constexpr std::array<std::pair<arb::Fault, const char*>, 4> kFaults{{
    {arb::Fault::None, "none"},
    {arb::Fault::InvocationThrows, "invocationThrows"},
    {arb::Fault::CommitmentThrows, "commitmentThrows"},
    {arb::Fault::CommandThrows, "commandThrows"},
}};
constexpr std::array<std::pair<arb::Truth, const char*>, 3> kTruths{{
    {arb::Truth::NotEvaluated, "notEvaluated"},
    {arb::Truth::False, "false"},
    {arb::Truth::True, "true"},
}};
constexpr std::array<std::pair<arb::Outcome, const char*>, 7> kOutcomes{{
    {arb::Outcome::NotEvaluated, "notEvaluated"},
    {arb::Outcome::Accepted, "accepted"},
    {arb::Outcome::Rejected, "rejected"},
    {arb::Outcome::CommandThrew, "commandThrew"},
    {arb::Outcome::VerifierThrew, "verifierThrew"},
    {arb::Outcome::CostFailed, "costFailed"},
    {arb::Outcome::NoDecision, "noDecision"},
}};
constexpr std::array<std::pair<arb::Selection, const char*>, 9> kSelections{{
    {arb::Selection::None, "none"},
    {arb::Selection::Held, "held"},
    {arb::Selection::Dwell, "dwell"},
    {arb::Selection::FirstApplicable, "firstApplicable"},
    {arb::Selection::LowestCost, "lowestCost"},
    {arb::Selection::RandomDraw, "randomDraw"},
    {arb::Selection::SequenceEnter, "sequenceEnter"},
    {arb::Selection::SequenceContinue, "sequenceContinue"},
    {arb::Selection::SequenceAdvance, "sequenceAdvance"},
}};
constexpr std::array<std::pair<arb::ContractViolation, const char*>, 4> kViolations{{
    {arb::ContractViolation::NotInvocable, "notInvocable"},
    {arb::ContractViolation::Committed, "committed"},
    {arb::ContractViolation::Threw, "threw"},
    {arb::ContractViolation::CostNotFinite, "costNotFinite"},
}};

template <typename E, std::size_t N>
const char* nameOf(const std::array<std::pair<E, const char*>, N>& table, E value) {
  for (const auto& [v, n] : table) {
    if (v == value) return n;
  }
  return "?";
}

template <typename E, std::size_t N>
std::string choices(const std::array<std::pair<E, const char*>, N>& table) {
  std::string text;
  for (const auto& entry : table) text += (text.empty() ? "" : ", ") + std::string("\"") + entry.second + "\"";
  return text;
}

// ----- reading with a path ------------------------------------------------------------------

/// A JSON value and where it is in the document: every error names the place. The path is
/// built only for an error, from the chain of parents (building it at every level made deep
/// documents quadratic); a parent must outlive its children.
class At {
 public:
  At(const Json& value, std::string path, const std::string& file) : v_(value), root_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& problem) const { throw FormatError(file_, path(), problem); }

  [[nodiscard]] std::string path() const {
    std::vector<const At*> chain;
    for (const At* a = this; a; a = a->parent_) chain.push_back(a);
    std::string out = chain.back()->root_;
    for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it) {
      const At& a = **it;
      if (a.isIndex_) {
        out += "[" + std::to_string(a.index_) + "]";
      } else {
        out += (out.empty() ? "" : ".") + a.key_;
      }
    }
    return out;
  }

  [[nodiscard]] const Json& json() const noexcept { return v_; }

  [[nodiscard]] At key(const std::string& name) const { return At(v_.at(name), this, name, 0, false); }
  [[nodiscard]] At index(std::size_t i) const { return At(v_.at(i), this, {}, i, true); }
  [[nodiscard]] bool has(const std::string& name) const { return v_.is_object() && v_.contains(name); }

  void expectObject(std::initializer_list<const char*> allowed) const {
    if (!v_.is_object()) fail("expected an object, found " + typeName());
    for (const auto& item : v_.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || item.key() == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail("unknown key \"" + item.key() + "\" (allowed: " + list + ")");
      }
    }
  }
  void expectArray() const {
    if (!v_.is_array()) fail("expected an array, found " + typeName());
  }
  [[nodiscard]] std::string string() const {
    if (!v_.is_string()) fail("expected a string, found " + typeName());
    return v_.get<std::string>();
  }
  [[nodiscard]] bool boolean() const {
    if (!v_.is_boolean()) fail("expected true or false, found " + typeName());
    return v_.get<bool>();
  }
  /// A number; with `allowSpecial`, also the strings "nan", "inf", "-inf".
  [[nodiscard]] double number(bool allowSpecial = false) const {
    if (allowSpecial && v_.is_string()) {
      const auto s = v_.get<std::string>();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      fail("expected a number or \"nan\", \"inf\", \"-inf\", found the string \"" + s + "\"");
    }
    if (!v_.is_number()) fail("expected a number, found " + typeName());
    return v_.get<double>();
  }
  [[nodiscard]] std::uint64_t unsignedInt() const {
    if (!v_.is_number_integer() || (v_.is_number_integer() && !v_.is_number_unsigned() && v_.get<std::int64_t>() < 0)) {
      fail("expected a non-negative integer, found " + typeName());
    }
    return v_.get<std::uint64_t>();
  }
  [[nodiscard]] std::int64_t integer() const {
    if (!v_.is_number_integer()) fail("expected an integer, found " + typeName());
    return v_.get<std::int64_t>();
  }
  template <typename E, std::size_t N>
  [[nodiscard]] E oneOf(const std::array<std::pair<E, const char*>, N>& table) const {
    const auto s = string();
    for (const auto& [value, name] : table) {
      if (s == name) return value;
    }
    fail("unknown value \"" + s + "\" (expected one of " + choices(table) + ")");
  }

  [[nodiscard]] std::string typeName() const {
    if (v_.is_number()) return "a number";
    if (v_.is_string()) return "a string";
    if (v_.is_boolean()) return "a boolean";
    if (v_.is_null()) return "null";
    if (v_.is_array()) return "an array";
    return "an object";
  }

 private:
  At(const Json& value, const At* parent, std::string key, std::size_t index, bool isIndex)
      : v_(value), parent_(parent), key_(std::move(key)), index_(index), isIndex_(isIndex), file_(parent->file_) {}

  const Json& v_;
  const At* parent_ = nullptr;
  std::string root_;  // the path of a chain's first element
  std::string key_;
  std::size_t index_ = 0;
  bool isIndex_ = false;
  const std::string& file_;
};

/// Builds the document like nlohmann's own DOM parser, and rejects what it would accept
/// silently or report without a place: a key given twice in one object (the later value would
/// win), and a number too large for a double. Iterative: nesting costs no stack.
class DomBuilder final : public nlohmann::json_sax<Json> {
 public:
  explicit DomBuilder(Json& root) : root_(root) {}

  bool null() override { return put(nullptr); }
  bool boolean(bool v) override { return put(v); }
  bool number_integer(number_integer_t v) override { return put(v); }
  bool number_unsigned(number_unsigned_t v) override { return put(v); }
  bool number_float(number_float_t v, const string_t&) override { return put(v); }
  bool string(string_t& v) override { return put(v); }
  bool binary(binary_t& v) override { return put(Json::binary(v)); }
  bool start_object(std::size_t) override {
    Json* j = put(Json::object());
    stack_.push_back({j, {}, 0});
    return true;
  }
  bool key(string_t& k) override {
    auto& top = stack_.back();
    if (top.value->contains(k)) {
      problem_ = "the key \"" + k + "\" is given twice in one object (which one counts would be a guess)";
      top.key = k;
      return false;
    }
    top.key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    Json* j = put(Json::array());
    stack_.push_back({j, {}, 0});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    position_ = position;
    if (e.id == 406) {  // out_of_range.406: number overflow
      problem_ = "the number " + token + " is too large for a double";
    } else {
      std::string what = e.what();
      const auto cut = what.find("syntax error");
      syntax_ = cut != std::string::npos ? what.substr(cut) : what;
    }
    return false;
  }

  /// Where the builder stopped, in the dotted form of the readers' messages.
  [[nodiscard]] std::string path() const {
    std::string out;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const auto& f = stack_[i];
      if (f.value->is_array()) {
        // The element being read: already added if it is a container being filled (a deeper frame).
        const auto index = i + 1 < stack_.size() ? f.value->size() - 1 : f.value->size();
        out += "[" + std::to_string(index) + "]";
      } else if (!f.key.empty()) {
        out += (out.empty() ? "" : ".") + f.key;
      }
    }
    return out;
  }

  std::string problem_;  // a place-bound problem (duplicate key, overflow)
  std::string syntax_;   // a syntax error
  std::size_t position_ = 0;

 private:
  struct Frame {
    Json* value;
    std::string key;
    std::size_t count;
  };

  template <typename V>
  Json* put(V&& v) {
    if (stack_.empty()) {
      root_ = Json(std::forward<V>(v));
      return &root_;
    }
    auto& top = stack_.back();
    ++top.count;
    if (top.value->is_array()) {
      top.value->push_back(Json(std::forward<V>(v)));
      return &top.value->back();
    }
    auto& slot = (*top.value)[top.key];
    slot = Json(std::forward<V>(v));
    return &slot;
  }

  Json& root_;
  std::vector<Frame> stack_;
};

Json parseJson(std::string_view text, const std::string& file) {
  Json doc;
  DomBuilder builder(doc);
  const bool ok = Json::sax_parse(text.begin(), text.end(), &builder, nlohmann::json::input_format_t::json, true);
  if (ok) return doc;
  if (!builder.problem_.empty()) throw FormatError(file, builder.path(), builder.problem_);
  // e.byte is the position of the error; turn it into line:column.
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i + 1 < builder.position_ && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  throw FormatError(file, "", "not valid JSON at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                                  builder.syntax_);
}

/// Like nlohmann's dump(2), but the indentation stops growing after kIndentCap levels, so that
/// the text of a deep graph stays linear in its size (two spaces per level made a 10,000-level
/// graph a gigabyte). Iterative: no recursion over the nesting. Identical to dump(2) for
/// documents less deep than the cap.
constexpr std::size_t kIndentCap = 100;

// Texts written into the files come from behaviors (names, reasons, exception messages) and may
// hold any bytes; the kernel's bounded texts may also cut a UTF-8 character. Invalid UTF-8 is
// written as U+FFFD instead of making the writer throw.
std::string dumpJson(const Json& json, int indent) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}

std::string pretty(const Json& root) {
  std::string out;
  struct Frame {
    const Json* container;
    Json::const_iterator next;
    std::size_t depth;
    bool first;
  };
  std::vector<Frame> stack;
  const auto indent = [&](std::size_t depth) { out.append(2 * std::min(depth, kIndentCap), ' '); };
  // Writes one value; a non-empty container opens a frame instead of being written at once.
  const auto value = [&](const Json& j, std::size_t depth) {
    if (j.is_structured() && !j.empty()) {
      out += j.is_object() ? "{\n" : "[\n";
      stack.push_back({&j, j.cbegin(), depth + 1, true});
    } else {
      out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
  };
  value(root, 0);
  while (!stack.empty()) {
    auto& f = stack.back();
    if (f.next == f.container->cend()) {
      out += "\n";
      indent(f.depth - 1);
      out += f.container->is_object() ? "}" : "]";
      stack.pop_back();
      continue;
    }
    if (!f.first) out += ",\n";
    f.first = false;
    indent(f.depth);
    const auto it = f.next++;
    if (f.container->is_object()) out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
    value(*it, f.depth);  // may push: `f` is not used after this
  }
  return out;
}

void expectHeader(const At& doc, const char* format) {
  if (!doc.has("format")) doc.fail(std::string("missing key \"format\" (expected \"") + format + "\")");
  const auto f = doc.key("format").string();
  if (f != format) doc.key("format").fail("expected \"" + std::string(format) + "\", found \"" + f + "\"");
  if (!doc.has("version")) doc.fail("missing key \"version\" (expected 1)");
  const auto v = doc.key("version").integer();
  if (v != 1) doc.key("version").fail("unsupported version " + std::to_string(v) + " (this build reads version 1)");
}

// ----- graph -----------------------------------------------------------------------------

/// One node's object without its options.
Json nodeObject(const arb::GraphStructure& s, std::size_t i) {
  const auto& n = s[i];
  Json j;
  j["name"] = n.name;
  j["kind"] = nameOf(kKinds, n.kind);
  const bool isOption = n.parent >= 0;
  if (isOption && n.flags.interruptable()) j["flags"] = Json::array({"interruptable"});
  if (isOption && s[static_cast<std::size_t>(n.parent)].kind == arb::NodeKind::Random) j["weight"] = n.weight;
  const std::array<bool, 4> on{n.contracts.alwaysInvocable, n.contracts.neverCommits, n.contracts.trusted,
                               n.contracts.noThrow};
  Json contracts = Json::array();
  for (std::size_t k = 0; k < on.size(); ++k) {
    if (on[k]) contracts.push_back(kContractNames[k]);
  }
  if (!contracts.empty()) j["contracts"] = contracts;
  if (n.kind == arb::NodeKind::Cost) {
    j["hysteresis"] = n.hysteresis;
    j["minDwell"] = n.minDwell;
    if (n.finiteCost) j["finiteCost"] = true;
  }
  if (n.kind == arb::NodeKind::Random) j["seed"] = n.seed;
  if (n.kind != arb::NodeKind::Behavior) j["options"] = Json::array();
  return j;
}

/// The tree below node `top`, built from the leaves up (no recursion: graphs can be deep).
Json writeNode(const arb::GraphStructure& s, std::size_t top) {
  std::vector<Json> built(s.size());
  auto last = top;
  while (!s[last].children.empty()) last = static_cast<std::size_t>(s[last].children.back());
  for (std::size_t i = last + 1; i-- > top;) {  // reverse pre-order: options before their arbitrator
    built[i] = nodeObject(s, i);
    for (const auto c : s[i].children) built[i]["options"].push_back(std::move(built[static_cast<std::size_t>(c)]));
  }
  return std::move(built[top]);
}

Json graphDocument(const arb::GraphStructure& structure) {
  Json doc;
  doc["format"] = "arbiter-graph";
  doc["version"] = 1;
  doc["root"] = writeNode(structure, 0);
  return doc;
}

/// Reads one node (not its options) and appends it; returns whether it lists options.
bool readOne(const At& at, arb::GraphStructure& out, std::int32_t parent, std::int32_t indexInParent) {
  at.expectObject({"name", "kind", "flags", "weight", "contracts", "hysteresis", "minDwell", "finiteCost", "seed", "options",
                   "comment"});
  arb::NodeInfo info;
  if (!at.has("name")) at.fail("missing key \"name\"");
  info.name = at.key("name").string();
  if (info.name.empty()) at.key("name").fail("a node needs a non-empty name");
  if (!at.has("kind")) at.fail("missing key \"kind\" (expected one of " + choices(kKinds) + ")");
  info.kind = at.key("kind").oneOf(kKinds);
  info.parent = parent;
  info.indexInParent = indexInParent;
  info.depth = parent < 0 ? 0 : out[static_cast<std::size_t>(parent)].depth + 1;
  const arb::NodeKind parentKind = parent < 0 ? arb::NodeKind::Behavior : out[static_cast<std::size_t>(parent)].kind;

  if (at.has("flags")) {
    const auto flags = at.key("flags");
    if (parent < 0) flags.fail("the root is no option of an arbitrator: it takes no flags");
    flags.expectArray();
    for (std::size_t k = 0; k < flags.json().size(); ++k) {
      const auto flag = flags.index(k).string();
      if (flag != "interruptable") flags.index(k).fail("unknown flag \"" + flag + "\" (expected \"interruptable\")");
      if (parentKind == arb::NodeKind::Sequence) {
        flags.index(k).fail("a sequence step cannot be interruptable (rule Q1)");
      }
      info.flags = info.flags | arb::OptionFlag::Interruptable;
    }
  }
  if (at.has("weight")) {
    const auto w = at.key("weight");
    if (parentKind != arb::NodeKind::Random || parent < 0) w.fail("a weight is only meaningful for an option of a random arbitrator");
    info.weight = w.number();
    if (!(std::isfinite(info.weight) && info.weight > 0.0)) w.fail("the weight must be finite and > 0 (rule R2)");
  }
  if (at.has("contracts")) {
    const auto c = at.key("contracts");
    c.expectArray();
    for (std::size_t k = 0; k < c.json().size(); ++k) {
      const auto name = c.index(k).string();
      bool* slot = nullptr;
      if (name == "alwaysInvocable") slot = &info.contracts.alwaysInvocable;
      if (name == "neverCommits") slot = &info.contracts.neverCommits;
      if (name == "trusted") slot = &info.contracts.trusted;
      if (name == "noThrow") slot = &info.contracts.noThrow;
      if (!slot) {
        c.index(k).fail("unknown contract \"" + name +
                        "\" (expected one of \"alwaysInvocable\", \"neverCommits\", \"trusted\", \"noThrow\")");
      }
      if (*slot) c.index(k).fail("contract \"" + name + "\" is listed twice");
      *slot = true;
    }
  }
  for (const char* key : {"hysteresis", "minDwell"}) {
    if (!at.has(key)) continue;
    const auto v = at.key(key);
    if (info.kind != arb::NodeKind::Cost) v.fail(std::string(key) + " is only meaningful for a cost arbitrator");
    const double x = v.number();
    if (!(std::isfinite(x) && x >= 0.0)) v.fail(std::string(key) + " must be finite and >= 0");
    (std::string(key) == "hysteresis" ? info.hysteresis : info.minDwell) = x;
  }
  if (at.has("finiteCost")) {
    const auto f = at.key("finiteCost");
    if (info.kind != arb::NodeKind::Cost) f.fail("finiteCost is a contract of cost arbitrators only (C5)");
    info.finiteCost = f.boolean();
  }
  if (at.has("seed")) {
    if (info.kind != arb::NodeKind::Random) at.key("seed").fail("a seed is only meaningful for a random arbitrator");
    info.seed = at.key("seed").unsignedInt();
  }
  const auto index = static_cast<std::int32_t>(out.size());
  if (parent >= 0) out[static_cast<std::size_t>(parent)].children.push_back(index);
  out.push_back(std::move(info));
  if (out[static_cast<std::size_t>(index)].kind == arb::NodeKind::Behavior) {
    if (at.has("options")) at.key("options").fail("a behavior has no options (only arbitrators do)");
    return false;
  }
  if (!at.has("options")) at.fail("missing key \"options\" (an arbitrator lists its options; [] for none)");
  at.key("options").expectArray();
  return true;
}

/// Reads the tree below `root` in pre-order, with a work list instead of a recursion. The At
/// of every node and options list stays alive (a deque) because error paths go through them.
void readNode(const At& root, arb::GraphStructure& out) {
  std::deque<At> places;
  struct Work {
    const At* at;
    std::int32_t parent;
    std::int32_t indexInParent;
  };
  std::vector<Work> work{{&root, -1, -1}};
  while (!work.empty()) {
    const auto w = work.back();
    work.pop_back();
    const auto index = static_cast<std::int32_t>(out.size());
    if (!readOne(*w.at, out, w.parent, w.indexInParent)) continue;
    const At& options = places.emplace_back(w.at->key("options"));
    for (std::size_t k = options.json().size(); k-- > 0;) {
      work.push_back({&places.emplace_back(options.index(k)), index, static_cast<std::int32_t>(k)});
    }
  }
}

arb::GraphStructure readGraphDocument(const At& doc) {
  doc.expectObject({"$schema", "format", "version", "description", "root"});
  expectHeader(doc, "arbiter-graph");
  if (doc.has("description")) (void)doc.key("description").string();
  if (!doc.has("root")) doc.fail("missing key \"root\" (the root node of the graph)");
  arb::GraphStructure structure;
  const auto root = doc.key("root");
  readNode(root, structure);
  try {
    arb::validateStructure(structure);
  } catch (const std::invalid_argument& e) {
    doc.fail(e.what());
  }
  return structure;
}

// ----- state and inputs ------------------------------------------------------------------

Json numberOrSpecial(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

Json writeState(const arb::GraphStructure& s, const arb::GraphState& state) {
  Json j;
  j["rootInControl"] = state.rootInControl;
  j["tick"] = state.tick;
  Json path = Json::array();
  for (std::int32_t i = state.rootInControl ? 0 : -1; i >= 0 && static_cast<std::size_t>(i) < s.size();) {
    path.push_back(s[static_cast<std::size_t>(i)].name);
    const auto k = state.activeOption[static_cast<std::size_t>(i)];
    i = k >= 0 && static_cast<std::size_t>(k) < s[static_cast<std::size_t>(i)].children.size()
            ? s[static_cast<std::size_t>(i)].children[static_cast<std::size_t>(k)]
            : -1;
  }
  j["activePath"] = path;
  j["activeOption"] = state.activeOption;
  j["activeSince"] = state.activeSince;
  j["rng"] = state.rng;
  return j;
}

arb::GraphState readState(const At& at, const arb::GraphStructure& s) {
  at.expectObject({"rootInControl", "tick", "activePath", "activeOption", "activeSince", "rng"});
  arb::GraphState state = initialState(s);
  if (at.has("rootInControl")) state.rootInControl = at.key("rootInControl").boolean();
  if (at.has("tick")) state.tick = at.key("tick").unsignedInt();
  const auto perNode = [&](const char* key, auto&& read) {
    if (!at.has(key)) return;
    const auto a = at.key(key);
    a.expectArray();
    if (a.json().size() != s.size()) {
      a.fail("expected one entry per node (" + std::to_string(s.size()) + "), found " + std::to_string(a.json().size()));
    }
    for (std::size_t i = 0; i < s.size(); ++i) read(a.index(i), i);
  };
  perNode("activeOption", [&](const At& v, std::size_t i) {
    const auto k = v.integer();
    if (k < -1 || k >= static_cast<std::int64_t>(s[i].children.size())) {
      v.fail("node '" + s[i].name + "' has " + std::to_string(s[i].children.size()) + " options; " + std::to_string(k) +
             " is no option index (-1 for none)");
    }
    state.activeOption[i] = static_cast<std::int32_t>(k);
  });
  perNode("activeSince", [&](const At& v, std::size_t i) { state.activeSince[i] = v.number(); });
  perNode("rng", [&](const At& v, std::size_t i) { state.rng[i] = v.unsignedInt(); });
  if (at.has("activePath")) at.key("activePath").expectArray();
  return state;
}

Json writeInputs(const arb::GraphStructure& s, arb::AbstractInputs in) {
  in.nodes.resize(s.size());
  Json rows = Json::array();
  for (std::size_t i = 0; i < s.size() && i < in.nodes.size(); ++i) {
    const auto& v = in.nodes[i];
    const bool leaf = s[i].kind == arb::NodeKind::Behavior;
    const bool costed = s[i].parent >= 0 && s[static_cast<std::size_t>(s[i].parent)].kind == arb::NodeKind::Cost;
    if (!leaf && !costed) continue;
    Json r;
    r["node"] = i;
    r["name"] = s[i].name;
    if (leaf) {
      r["invocation"] = v.invocation;
      r["commitment"] = v.commitment;
      r["accepted"] = v.accepted;
      r["fault"] = nameOf(kFaults, v.fault);
    }
    if (costed) r["cost"] = numberOrSpecial(v.cost);
    rows.push_back(r);
  }
  return rows;
}

arb::AbstractInputs readInputs(const At& at, const arb::GraphStructure& s) {
  at.expectArray();
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  for (std::size_t k = 0; k < at.json().size(); ++k) {
    const auto r = at.index(k);
    r.expectObject({"node", "name", "invocation", "commitment", "accepted", "cost", "fault"});
    if (!r.has("node")) r.fail("missing key \"node\" (the node index, pre-order, root = 0)");
    const auto node = r.key("node").integer();
    if (node < 0 || node >= static_cast<std::int64_t>(s.size())) {
      r.key("node").fail("no node " + std::to_string(node) + " (the graph has " + std::to_string(s.size()) + ")");
    }
    const auto i = static_cast<std::size_t>(node);
    if (r.has("name") && r.key("name").string() != s[i].name) {
      r.key("name").fail("node " + std::to_string(i) + " is '" + s[i].name + "', not '" + r.key("name").string() + "'");
    }
    auto& v = in.nodes[i];
    if (r.has("invocation")) v.invocation = r.key("invocation").boolean();
    if (r.has("commitment")) v.commitment = r.key("commitment").boolean();
    if (r.has("accepted")) v.accepted = r.key("accepted").boolean();
    if (r.has("cost")) v.cost = r.key("cost").number(true);
    if (r.has("fault")) v.fault = r.key("fault").oneOf(kFaults);
  }
  return in;
}

// ----- traces ----------------------------------------------------------------------------

Json writeRecord(const arb::NodeRecord& r) {
  Json j;
  j["invocation"] = nameOf(kTruths, r.invocation);
  j["commitment"] = nameOf(kTruths, r.commitment);
  j["outcome"] = nameOf(kOutcomes, r.outcome);
  if (!r.reason.empty()) j["reason"] = r.reason.str();
  if (!r.exception.empty()) j["exception"] = r.exception.str();
  if (r.hasCost) {
    j["cost"] = numberOrSpecial(r.cost);
    j["effectiveCost"] = numberOrSpecial(r.effectiveCost);
  }
  j["activeBefore"] = r.activeBefore;
  j["activeAfter"] = r.activeAfter;
  if (r.gainedControl) j["gainedControl"] = true;
  if (r.lostControl) j["lostControl"] = true;
  if (r.selection != arb::Selection::None) j["selection"] = nameOf(kSelections, r.selection);
  if (r.selectedOption >= 0) j["selectedOption"] = r.selectedOption;
  if (r.violations != arb::ContractViolation::None) {
    Json v = Json::array();
    for (const auto& [bit, name] : kViolations) {
      if (arb::has(r.violations, bit)) v.push_back(name);
    }
    j["violations"] = v;
  }
  return j;
}

arb::NodeRecord readRecord(const At& at) {
  at.expectObject({"invocation", "commitment", "outcome", "reason", "exception", "cost", "effectiveCost", "activeBefore",
                   "activeAfter", "gainedControl", "lostControl", "selection", "selectedOption", "violations"});
  arb::NodeRecord r;
  if (at.has("invocation")) r.invocation = at.key("invocation").oneOf(kTruths);
  if (at.has("commitment")) r.commitment = at.key("commitment").oneOf(kTruths);
  if (at.has("outcome")) r.outcome = at.key("outcome").oneOf(kOutcomes);
  if (at.has("reason")) r.reason.assign(at.key("reason").string());
  if (at.has("exception")) r.exception.assign(at.key("exception").string());
  if (at.has("cost")) {
    r.hasCost = true;
    r.cost = at.key("cost").number(true);
    r.effectiveCost = at.has("effectiveCost") ? at.key("effectiveCost").number(true) : r.cost;
  }
  if (at.has("activeBefore")) r.activeBefore = at.key("activeBefore").boolean();
  if (at.has("activeAfter")) r.activeAfter = at.key("activeAfter").boolean();
  if (at.has("gainedControl")) r.gainedControl = at.key("gainedControl").boolean();
  if (at.has("lostControl")) r.lostControl = at.key("lostControl").boolean();
  if (at.has("selection")) r.selection = at.key("selection").oneOf(kSelections);
  if (at.has("selectedOption")) r.selectedOption = static_cast<std::int32_t>(at.key("selectedOption").integer());
  if (at.has("violations")) {
    const auto v = at.key("violations");
    v.expectArray();
    for (std::size_t k = 0; k < v.json().size(); ++k) r.violations = r.violations | v.index(k).oneOf(kViolations);
  }
  return r;
}

}  // namespace

FormatError::FormatError(std::string file, std::string where, std::string problem)
    : std::runtime_error((file.empty() ? std::string() : file + ": ") + (where.empty() ? std::string() : where + ": ") +
                         problem),
      file_(std::move(file)),
      where_(std::move(where)),
      problem_(std::move(problem)) {}

std::string readText(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FormatError(path.string(), "", "is a directory, not a file");
  // Regular files and pipes only: a device such as /dev/zero (which a replay file may name as its
  // graph file) would be read forever.
  const auto status = std::filesystem::status(path, ec);
  if (!ec && status.type() != std::filesystem::file_type::regular && status.type() != std::filesystem::file_type::fifo) {
    throw FormatError(path.string(), "", "not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path.string(), "", "cannot open the file");
  std::ostringstream text;
  try {
    text << in.rdbuf();
  } catch (const std::exception& e) {
    throw FormatError(path.string(), "", std::string("cannot read the file: ") + e.what());
  }
  if (in.bad()) throw FormatError(path.string(), "", "cannot read the file");
  return text.str();
}

std::string checkTraceAgainst(const arb::GraphStructure& s, const arb::DecisionTrace& t, const std::string& file,
                              std::size_t line) {
  const std::string where = file + (line > 0 ? ":line " + std::to_string(line) : std::string()) + ": ";
  if (t.nodes.size() != s.size()) {
    return where + "nodes: " + std::to_string(t.nodes.size()) + " node records, the graph has " + std::to_string(s.size()) +
           " nodes";
  }
  if (t.selectedLeaf != -1 && (t.selectedLeaf < 0 || static_cast<std::size_t>(t.selectedLeaf) >= s.size() ||
                               s[static_cast<std::size_t>(t.selectedLeaf)].kind != arb::NodeKind::Behavior)) {
    return where + "selectedLeaf: " + std::to_string(t.selectedLeaf) +
           " is no behavior of the graph (-1 for none, else the node index of a behavior)";
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = t.nodes[i].selectedOption;
    if (k == -1) continue;
    if (k < -1 || static_cast<std::size_t>(k) >= s[i].children.size()) {
      return where + "nodes[" + std::to_string(i) + "].selectedOption: " + std::to_string(k) + " is no option of '" + s[i].name +
             "' (it has " + std::to_string(s[i].children.size()) + "; -1 for none)";
    }
  }
  return "";
}

std::string writeGraph(const arb::GraphStructure& structure) {
  if (structure.empty()) throw std::invalid_argument("writeGraph: empty structure");
  return pretty(graphDocument(structure)) + "\n";
}

arb::GraphStructure parseGraph(std::string_view text, const std::string& file) {
  const Json doc = parseJson(text, file);
  return readGraphDocument(At(doc, "", file));
}

arb::GraphStructure readGraphFile(const std::filesystem::path& path) {
  return parseGraph(readText(path), path.string());
}

arb::GraphState initialState(const arb::GraphStructure& structure) {
  arb::GraphState s;
  s.activeOption.assign(structure.size(), -1);
  s.activeSince.assign(structure.size(), 0.0);
  for (const auto& n : structure) s.rng.push_back(n.seed);
  return s;
}

std::string writeReplay(const ReplayFile& replay) {
  Json doc;
  doc["format"] = "arbiter-replay";
  doc["version"] = 1;
  if (!replay.invariant.empty()) doc["invariant"] = replay.invariant;
  if (!replay.description.empty()) doc["description"] = replay.description;
  if (!replay.graphFile.empty()) {
    doc["graphFile"] = replay.graphFile;
  } else {
    doc["graph"] = graphDocument(replay.structure);
  }
  doc["state"] = writeState(replay.structure, replay.state);
  Json ticks = Json::array();
  for (const auto& t : replay.ticks) {
    Json j;
    j["time"] = t.time;
    j["inputs"] = writeInputs(replay.structure, t.inputs);
    ticks.push_back(j);
  }
  doc["ticks"] = ticks;
  return pretty(doc) + "\n";
}

std::string graphPathForReplay(const std::filesystem::path& graph, const std::filesystem::path& replayDir) {
  std::error_code ec;
  const auto absoluteGraph = std::filesystem::weakly_canonical(std::filesystem::absolute(graph), ec);
  if (ec) return std::filesystem::absolute(graph).string();
  const auto absoluteDir = std::filesystem::weakly_canonical(std::filesystem::absolute(replayDir), ec);
  if (ec) return absoluteGraph.string();
  const auto relative = absoluteGraph.lexically_relative(absoluteDir);
  return relative.empty() ? absoluteGraph.string() : relative.generic_string();
}

ReplayFile parseReplay(std::string_view text, const std::string& file, const std::filesystem::path& baseDir) {
  const Json json = parseJson(text, file);
  const At doc(json, "", file);
  doc.expectObject({"$schema", "format", "version", "invariant", "description", "graph", "graphFile", "state", "ticks"});
  expectHeader(doc, "arbiter-replay");
  ReplayFile r;
  if (doc.has("invariant")) r.invariant = doc.key("invariant").string();
  if (doc.has("description")) r.description = doc.key("description").string();
  if (doc.has("graph") == doc.has("graphFile")) doc.fail("expected exactly one of \"graph\" (inline) and \"graphFile\" (a path)");
  if (doc.has("graph")) {
    r.structure = readGraphDocument(doc.key("graph"));
  } else {
    r.graphFile = doc.key("graphFile").string();
    std::filesystem::path p(r.graphFile);
    if (p.is_relative() && !baseDir.empty()) p = baseDir / p;
    r.structure = readGraphFile(p);
  }
  r.state = doc.has("state") ? readState(doc.key("state"), r.structure) : initialState(r.structure);
  if (!doc.has("ticks")) doc.fail("missing key \"ticks\" (the input rows to run)");
  const auto ticks = doc.key("ticks");
  ticks.expectArray();
  for (std::size_t k = 0; k < ticks.json().size(); ++k) {
    const auto t = ticks.index(k);
    t.expectObject({"time", "inputs"});
    ReplayTick tick;
    if (t.has("time")) tick.time = t.key("time").number();
    if (!t.has("inputs")) t.fail("missing key \"inputs\"");
    tick.inputs = readInputs(t.key("inputs"), r.structure);
    r.ticks.push_back(std::move(tick));
  }
  return r;
}

ReplayFile readReplayFile(const std::filesystem::path& path) {
  return parseReplay(readText(path), path.string(), path.parent_path());
}

std::string writeTraceLine(const arb::DecisionTrace& trace) {
  Json j;
  j["tick"] = trace.tick;
  j["time"] = trace.time.count();
  j["decided"] = trace.decided;
  j["selectedLeaf"] = trace.selectedLeaf;
  j["summary"] = trace.summary.str();
  Json nodes = Json::array();
  for (const auto& r : trace.nodes) nodes.push_back(writeRecord(r));
  j["nodes"] = nodes;
  return dumpJson(j, -1);
}

arb::DecisionTrace parseTraceLine(std::string_view text, const std::string& file, std::size_t line) {
  const std::string where = line > 0 ? "line " + std::to_string(line) : std::string();
  const Json json = parseJson(text, file.empty() ? where : file + (where.empty() ? "" : ":" + where));
  const std::string label = file.empty() ? where : file + (where.empty() ? "" : ":" + where);
  const At doc(json, "", label);
  doc.expectObject({"tick", "time", "decided", "selectedLeaf", "summary", "nodes"});
  arb::DecisionTrace t;
  if (doc.has("tick")) t.tick = doc.key("tick").unsignedInt();
  if (doc.has("time")) t.time = arb::Time{doc.key("time").number()};
  if (doc.has("decided")) t.decided = doc.key("decided").boolean();
  if (doc.has("selectedLeaf")) t.selectedLeaf = static_cast<std::int32_t>(doc.key("selectedLeaf").integer());
  if (doc.has("summary")) t.summary.assign(doc.key("summary").string());
  if (doc.has("nodes")) {
    const auto nodes = doc.key("nodes");
    nodes.expectArray();
    for (std::size_t k = 0; k < nodes.json().size(); ++k) t.nodes.push_back(readRecord(nodes.index(k)));
  }
  return t;
}

std::vector<arb::DecisionTrace> readTraceFile(const std::filesystem::path& path, std::vector<std::size_t>* lines) {
  const auto text = readText(path);
  std::vector<arb::DecisionTrace> out;
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    out.push_back(parseTraceLine(line, path.string(), number));
    if (lines) lines->push_back(number);
  }
  return out;
}

}  // namespace arbiter::verification
