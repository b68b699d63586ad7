#include "engine/scene/scene_yaml.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace twin::engine {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string Describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + ShortText(n.Scalar()) + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

}  // namespace

SceneNode::SceneNode(YAML::Node node, std::shared_ptr<const SceneSource> source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

std::string SceneNode::Location() const {
  // the longest overridden prefix of this path came from the command line
  for (std::string p = path_;; p = p.substr(0, p.rfind('.'))) {
    if (source_->overridden.count(p)) return "--set " + p;
    if (p.find('.') == std::string::npos) break;
  }
  const YAML::Mark mark = node_.Mark();
  if (mark.line < 0) return source_->file;
  return source_->file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void SceneNode::FailFor(const std::string& path, const std::string& what) const {
  throw SceneError(Location() + ": " + path + ": " + what);
}

void SceneNode::Fail(const std::string& what) const {
  throw SceneError(Location() + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + what);
}

bool SceneNode::Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

SceneNode SceneNode::Child(const std::string& key) const {
  if (!node_.IsMap()) Fail("expected a map with key '" + key + "', got " + Describe(node_));
  const YAML::Node child = node_[key];
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  if (!child.IsDefined()) Fail("missing required key '" + key + "'");
  return SceneNode(child, source_, child_path);
}

std::optional<SceneNode> SceneNode::Optional(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

SceneNode SceneNode::At(size_t i) const { return SceneNode(node_[i], source_, path_ + "[" + std::to_string(i) + "]"); }

void SceneNode::AllowKeys(const std::vector<std::string>& keys) const {
  if (!node_.IsMap()) Fail("expected a map, got " + Describe(node_));
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      SceneNode(it->first, source_, path_).Fail("a key must be a plain name, got " + Describe(it->first));
    }
    const std::string key = it->first.Scalar();
    bool known = false;
    for (const std::string& k : keys) known = known || key == k;
    if (!known) {
      SceneNode(it->first, source_, path_.empty() ? key : path_ + "." + key)
          .Fail("unknown key '" + ShortText(key) + "'; allowed here: " + Join(keys));
    }
  }
}

double SceneNode::AsDouble() const {
  if (!node_.IsScalar()) Fail("expected a number, got " + Describe(node_));
  double v = 0;
  if (!YAML::convert<double>::decode(node_, v) || !std::isfinite(v))
    Fail("expected a finite number, got " + Describe(node_));
  return v;
}

long long SceneNode::AsInt() const {
  if (!node_.IsScalar()) Fail("expected an integer, got " + Describe(node_));
  long long v = 0;
  if (!YAML::convert<long long>::decode(node_, v)) Fail("expected an integer, got " + Describe(node_));
  return v;
}

bool SceneNode::AsBool() const {
  bool v = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v))
    Fail("expected true or false, got " + Describe(node_));
  return v;
}

std::string SceneNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string, got " + Describe(node_));
  return node_.Scalar();
}

std::vector<double> SceneNode::AsDoubleList() const {
  if (!node_.IsSequence()) Fail("expected a list of numbers, got " + Describe(node_));
  std::vector<double> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back(At(i).AsDouble());
  return out;
}

Eigen::MatrixXd SceneNode::AsMatrix() const {
  if (!node_.IsSequence() || node_.size() == 0) Fail("expected a matrix as a list of rows, got " + Describe(node_));
  if (!node_[0].IsSequence()) {
    const std::vector<double> row = AsDoubleList();
    return Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<Eigen::Index>(row.size()));
  }
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < node_.size(); ++i) {
    rows.push_back(At(i).AsDoubleList());
    if (rows.back().size() != rows.front().size()) At(i).Fail("all rows of a matrix must have the same length");
  }
  Eigen::MatrixXd M(rows.size(), rows.front().size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) M(i, j) = rows[i][j];
  return M;
}

std::string ShortText(const std::string& text) {
  constexpr size_t kMax = 60;
  if (text.size() <= kMax) return text;
  size_t cut = kMax;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  return text.substr(0, cut) + "… (" + std::to_string(text.size()) + " characters)";
}

namespace {

std::string At(const std::string& where, const YAML::Mark& mark) {
  // an empty document has no mark: its start
  const int line = mark.line < 0 ? 0 : mark.line, column = mark.column < 0 ? 0 : mark.column;
  return where + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1);
}

// A document's values, counted as a reader walks them (an alias counts its anchor's
// values again): a thousand times the largest shipped file's (208), so that nine
// levels of ten aliases (10^9 values from a few hundred bytes) are refused at once
// instead of read for minutes
constexpr std::size_t kMaxValues = 200'000;
// and its bytes, checked before it is parsed: the values at about 10 bytes each
// (docs/resources.md gives the time and memory a file this size takes)
constexpr std::uintmax_t kMaxFileBytes = 2'000'000;

// keys are plain names, each once per map; nesting and the values walked are bounded
void CheckStructure(const YAML::Node& node, const std::string& where, int depth, std::size_t& values) {
  if (depth > 64) throw SceneError(At(where, node.Mark()) + ": the document nests deeper than 64 levels");
  if (++values > kMaxValues) {
    throw SceneError(At(where, node.Mark()) + ": the document holds more than " + std::to_string(kMaxValues) +
                     " values (with its YAML aliases expanded); no scene or rig needs as many");
  }
  if (node.IsSequence()) {
    for (const YAML::Node& e : node) CheckStructure(e, where, depth + 1, values);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) throw SceneError(At(where, it->first.Mark()) + ": a key must be a plain name");
    const std::string key = it->first.Scalar();
    const auto [first, inserted] = seen.emplace(key, it->first.Mark());
    if (!inserted) {
      throw SceneError(At(where, it->first.Mark()) + ": duplicate key '" + ShortText(key) + "' (first at line " +
                       std::to_string(first->second.line + 1) + ")");
    }
    CheckStructure(it->second, where, depth + 1, values);
  }
}

// the one document of a scene file
YAML::Node LoadDocument(std::istream& in, const std::string& where) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(in);
  } catch (const YAML::Exception& e) {
    throw SceneError(At(where, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1)
    throw SceneError(At(where, docs[1].Mark()) + ": a scene is one YAML document; a second one starts here");
  if (docs.empty()) return YAML::Node();
  std::size_t values = 0;
  CheckStructure(docs[0], where, 0, values);
  return docs[0];
}

}  // namespace

SceneNode LoadSceneYaml(const std::string& file, const std::vector<std::string>& overrides) {
  auto source = std::make_shared<SceneSource>();
  source->file = file;
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": cannot open the file");
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (!ec && bytes > kMaxFileBytes) {
    throw SceneError(file + ":1:1: the file holds " + std::to_string(bytes) + " bytes; a scene or rig file is at most " +
                     std::to_string(kMaxFileBytes) + " bytes (long lists belong in a trace file)");
  }
  YAML::Node root = LoadDocument(in, file);
  if (!root.IsMap()) {
    throw SceneError(At(file, root.Mark()) + ": a scene must be a map of sections, got " + Describe(root));
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key.path=value");
    const std::string path = o.substr(0, eq);
    std::istringstream text(o.substr(eq + 1));
    YAML::Node value = LoadDocument(text, "--set " + path);
    YAML::Node cur = root;
    std::stringstream parts(path);
    std::string part, walked;
    std::vector<std::string> keys;
    while (std::getline(parts, part, '.')) {
      if (part.empty()) throw SceneError("--set " + o + ": empty key in the path");
      keys.push_back(part);
    }
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
      walked += (i ? "." : "") + keys[i];
      if (cur[keys[i]].IsDefined() && !cur[keys[i]].IsMap())
        throw SceneError("--set " + path + ": '" + walked + "' is not a section");
      if (!cur[keys[i]].IsDefined()) cur[keys[i]] = YAML::Node(YAML::NodeType::Map);
      cur.reset(cur[keys[i]]);
    }
    cur[keys.back()] = value;
    source->overridden.insert(path);
  }
  return SceneNode(root, source, "");
}

}  // namespace twin::engine
