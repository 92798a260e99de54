#pragma once
// A compact notation for graphs in tests, so that each case reads like the semantics:
//
//   P:Root(A, S(Enter, P(X, LR!)), F!)
//
// node      := ['~'] behavior | ['~'] arbitrator
// behavior  := NAME ['!'] ['{' contract {',' contract} '}'] ['=' WEIGHT]
//              '!' = last resort (alwaysInvocable, trusted, noThrow); contracts: inv, never,
//              trusted, nothrow
// arbitrator:= KIND [':' NAME] ['[' setting {',' setting} ']'] ['=' WEIGHT] '(' [node {',' node}] ')'
//              KIND: P priority, S sequence, R random, C cost; settings of C: h=X, d=X, finite;
//              of R: seed=N
// '~' marks an option interruptable; '=W' its weight under a random arbitrator. Unnamed
// arbitrators are named by kind and index (P0, S3, ...).

#include <cctype>
#include <stdexcept>
#include <string>
#include <string_view>

#include "arbiter/arbitration/abstract.hpp"

namespace arbiter::test {

namespace arbt = arbiter::arbitration;

class GraphText {
 public:
  explicit GraphText(std::string_view text) : t_(text) {}

  arbt::GraphStructure parse() {
    node(-1);
    skip();
    if (p_ != t_.size()) fail("trailing text");
    arbt::validateStructure(s_);
    return s_;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument("graph text at " + std::to_string(p_) + ": " + what + " in \"" + std::string(t_) + "\"");
  }
  void skip() {
    while (p_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[p_]))) ++p_;
  }
  bool eat(char c) {
    skip();
    if (p_ < t_.size() && t_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  std::string word() {
    skip();
    const auto start = p_;
    while (p_ < t_.size() && (std::isalnum(static_cast<unsigned char>(t_[p_])) || t_[p_] == '_' || t_[p_] == '.' || t_[p_] == '-')) ++p_;
    if (start == p_) fail("expected a name");
    return std::string(t_.substr(start, p_ - start));
  }

  void node(std::int32_t parent) {
    arbt::NodeInfo info;
    info.parent = parent;
    if (parent >= 0) {
      auto& pa = s_[static_cast<std::size_t>(parent)];
      info.indexInParent = static_cast<std::int32_t>(pa.children.size());
      info.depth = pa.depth + 1;
      pa.children.push_back(static_cast<std::int32_t>(s_.size()));
    }
    if (eat('~')) info.flags = arbt::OptionFlag::Interruptable;
    const auto name = word();
    skip();
    const bool arbitrator = p_ < t_.size() && (t_[p_] == '(' || t_[p_] == ':' || t_[p_] == '[') && name.size() == 1 &&
                            std::string_view("PSRC").find(name[0]) != std::string_view::npos;
    const auto index = s_.size();
    if (!arbitrator) {
      info.kind = arbt::NodeKind::Behavior;
      info.name = name;
      if (eat('!')) info.contracts = arbt::Contracts::lastResort();
      if (eat('{')) {
        do {
          const auto c = word();
          if (c == "inv") info.contracts.alwaysInvocable = true;
          else if (c == "never") info.contracts.neverCommits = true;
          else if (c == "trusted") info.contracts.trusted = true;
          else if (c == "nothrow") info.contracts.noThrow = true;
          else fail("unknown contract " + c);
        } while (eat(','));
        if (!eat('}')) fail("expected }");
      }
      if (eat('=')) info.weight = std::stod(word());
      s_.push_back(info);
      return;
    }
    info.kind = name == "P" ? arbt::NodeKind::Priority : name == "S" ? arbt::NodeKind::Sequence
              : name == "R" ? arbt::NodeKind::Random : arbt::NodeKind::Cost;
    info.name = eat(':') ? word() : name + std::to_string(index);
    if (eat('[')) {
      do {
        const auto key = word();
        if (key == "finite") {
          info.finiteCost = true;
          continue;
        }
        if (!eat('=')) fail("expected = after " + key);
        const auto value = word();
        if (key == "h") info.hysteresis = std::stod(value);
        else if (key == "d") info.minDwell = std::stod(value);
        else if (key == "seed") info.seed = std::stoull(value);
        else fail("unknown setting " + key);
      } while (eat(','));
      if (!eat(']')) fail("expected ]");
    }
    if (eat('=')) info.weight = std::stod(word());
    s_.push_back(info);
    if (!eat('(')) fail("expected (");
    if (!eat(')')) {
      do node(static_cast<std::int32_t>(index));
      while (eat(','));
      if (!eat(')')) fail("expected )");
    }
  }

  std::string_view t_;
  std::size_t p_ = 0;
  arbt::GraphStructure s_;
};

inline arbt::GraphStructure graph(std::string_view text) { return GraphText(text).parse(); }

/// The index of the first node with this name (throws if there is none).
inline std::int32_t nodeNamed(const arbt::GraphStructure& s, std::string_view name) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].name == name) return static_cast<std::int32_t>(i);
  }
  throw std::invalid_argument("no node named " + std::string(name));
}

}  // namespace arbiter::test
