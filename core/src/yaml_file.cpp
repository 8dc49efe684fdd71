#include "vantage/yaml_file.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "vantage/errors.hpp"

namespace fs = std::filesystem;

namespace vantage {

namespace {
std::string at(const std::string& source, const YAML::Mark& m) {
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// Aliases make the document a graph: one that names its own anchor ('c: &c [*c]') is a cycle,
// and a few nested ones expand a small file into billions of nodes (the "billion laughs").
// Everything after parsing walks the tree, so both are refused here, where the marks are known.
constexpr std::size_t kMaxYamlNodes = 100000;
constexpr std::size_t kMaxYamlDepth = 64;

struct TreeWalk {
  const std::string& source;
  std::vector<YAML::Node> ancestors;
  std::size_t visited = 0;

  // A key given twice in one mapping: yaml-cpp keeps both and a lookup finds the first, so the
  // second would be ignored without a word.
  void check(const YAML::Node& n, const std::string& path) {
    for (const YAML::Node& a : ancestors)
      if (a.is(n))
        throw ConfigError(at(source, n.Mark()) + ": '" + (path.empty() ? "(document)" : path) +
                          "' is an alias of a node that contains it (an anchor used inside itself); YAML " +
                          "aliases must not form a cycle");
    if (++visited > kMaxYamlNodes)
      throw ConfigError(at(source, n.Mark()) + ": the document expands to more than " + std::to_string(kMaxYamlNodes) +
                        " nodes through its aliases (at '" + path +
                        "'); a config is small: write the values out or use fewer nested aliases");
    if (ancestors.size() >= kMaxYamlDepth)
      throw ConfigError(at(source, n.Mark()) + ": nested more than " + std::to_string(kMaxYamlDepth) +
                        " levels deep (at '" + path + "')");
    if (!n.IsMap() && !n.IsSequence()) return;
    ancestors.push_back(n);
    if (n.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : n) {
        // Every reader looks keys up by name; a key that is a collection or empty ('{a: 1}: 2',
        // '? : 3') would reach them as a yaml-cpp conversion error (found by fuzz_sweep).
        if (!kv.first.IsScalar())
          throw ConfigError(at(source, kv.first.Mark()) + ": a key in '" + (path.empty() ? "(document)" : path) +
                            "' is " +
                            (kv.first.IsMap()        ? "a mapping"
                             : kv.first.IsSequence() ? "a list"
                                                     : "empty") +
                            "; keys are plain names (quote it if it holds '{', '[' or ':')");
        const std::string k = kv.first.Scalar();
        const std::string dotted = path.empty() ? k : path + "." + k;
        auto [it, fresh] = seen.emplace(k, kv.first.Mark());
        if (!fresh)
          throw ConfigError(at(source, kv.first.Mark()) + ": duplicate key '" + dotted + "' (first given at line " +
                            std::to_string(it->second.line + 1) + "); each key may appear once");
        check(kv.second, dotted);
      }
    } else {
      for (std::size_t i = 0; i < n.size(); ++i) check(n[i], path + "[" + std::to_string(i) + "]");
    }
    ancestors.pop_back();
  }
};
// Only marks where each document starts. yaml-cpp 0.7 (Debian 12) has a token that no rule
// consumes (',' outside a flow collection, in many contexts): the parser then "starts" an empty
// document at the same mark for ever, and YAML::LoadAll grows its list until memory runs out
// (found by fuzz_config and fuzz_scene_file). Counting documents here, at most three, is bounded.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

bool sameMark(const YAML::Mark& a, const YAML::Mark& b) { return a.pos == b.pos; }

// Refuses a second document, and the parser's endless loop, before anything builds nodes.
void requireOneDocument(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts docs;
  for (int i = 0; i < 3 && parser.HandleNextDocument(docs); ++i) {
  }
  const auto& s = docs.starts;
  for (std::size_t i = 1; i < s.size(); ++i)
    if (sameMark(s[i - 1], s[i])) {
      const char c = s[i].pos >= 0 && static_cast<std::size_t>(s[i].pos) < text.size() ? text[s[i].pos] : '?';
      throw ConfigError(at(source, s[i]) + ": YAML syntax error: unexpected '" + std::string(1, c) + "'" +
                        (c == ',' ? " (a ',' outside [ ] or { } must be quoted)" : ""));
    }
  if (s.size() > 1)
    throw ConfigError(at(source, s[1]) +
                      ": a second YAML document ('---'); a file holds one (the first starts at line " +
                      std::to_string(s[0].line + 1) + ")");
}
}  // namespace

YAML::Node parseYaml(const std::string& text, const std::string& source) {
  // yaml-cpp skips a NUL byte and then hangs on the ',' after it (found by fuzz_config:
  // "\0,d..."), and YAML is text: refused, whatever follows.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw ConfigError(source + ": holds a NUL byte (at offset " + std::to_string(nul) + "); YAML is a text format");
  YAML::Node doc;
  try {
    requireOneDocument(text, source);
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(at(source, e.mark) + ": YAML syntax error: " + e.msg);
  }
  TreeWalk{source, {}}.check(doc, "");
  return doc;
}

YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ConfigError(path + ": cannot open " + what + " (no such file)");
  if (fs::is_directory(st)) throw ConfigError(path + ": is a directory, not a " + what + " (a YAML file)");
  if (!fs::is_regular_file(st))
    throw ConfigError(path + ": is not a regular file (a device or a pipe?); a " + what + " is a YAML file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxYamlBytes)
    throw ConfigError(path + ": " + std::to_string(size) + " bytes; a " + what + " is a small YAML file (at most " +
                      std::to_string(kMaxYamlBytes >> 20) + " MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + " (not readable)");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find('\0') != std::string::npos)
    throw ConfigError(path + ": holds binary data (a NUL byte); a " + what + " is a YAML text file");
  return parseYaml(text, path);
}

}  // namespace vantage
