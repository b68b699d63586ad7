#include "engine/scene/scene_yaml.h"

#include <cmath>
#include <fstream>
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
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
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
    const std::string key = it->first.as<std::string>();
    bool known = false;
    for (const std::string& k : keys) known = known || key == k;
    if (!known) {
      SceneNode(it->first, source_, path_.empty() ? key : path_ + "." + key)
          .Fail("unknown key '" + key + "'; allowed here: " + Join(keys));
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

SceneNode LoadSceneYaml(const std::string& file, const std::vector<std::string>& overrides) {
  auto source = std::make_shared<SceneSource>();
  source->file = file;
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": cannot open the scene file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw SceneError(file + ": a scene must be a map of sections");
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key.path=value");
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw SceneError("--set " + path + ": the value is not valid YAML: " + e.msg);
    }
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
