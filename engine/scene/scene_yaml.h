// Strict reading of scene files: every value is looked up through a SceneNode that
// knows its file, line, column and key path, so a user's mistake is reported as
//   scenes/x.yaml:12:7: sampling.period_s: must be > 0 (got -0.02)
// An unknown key, a wrong type, a missing required value and an out-of-range value
// are all SceneErrors. Values set with `--set key.path=value` are reported as
// coming from the command line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"

namespace twin::engine {

class SceneError : public core::UserError {
 public:
  explicit SceneError(const std::string& what) : core::UserError(what) {}
};

// Where values came from: the file and the key paths overridden on the command line.
struct SceneSource {
  std::string file;
  std::set<std::string> overridden;  // key paths set with --set
};

class SceneNode {
 public:
  SceneNode(YAML::Node node, std::shared_ptr<const SceneSource> source, std::string path);

  const std::string& path() const { return path_; }
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsNull() const { return node_.IsNull(); }
  size_t size() const { return node_.size(); }

  bool Has(const std::string& key) const;
  SceneNode Child(const std::string& key) const;  // required
  std::optional<SceneNode> Optional(const std::string& key) const;
  SceneNode At(size_t i) const;  // sequence element

  // unknown keys (and a non-map) are errors naming the key and the allowed ones
  void AllowKeys(const std::vector<std::string>& keys) const;

  double AsDouble() const;
  long long AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubleList() const;
  Eigen::MatrixXd AsMatrix() const;  // list of rows; a flat list is one row

  [[noreturn]] void Fail(const std::string& what) const;
  // a problem of `path` (at or below this node) reported at this node's location
  [[noreturn]] void FailFor(const std::string& path, const std::string& what) const;
  std::string Location() const;

 private:
  YAML::Node node_;
  std::shared_ptr<const SceneSource> source_;
  std::string path_;
};

// `text` cut to 60 characters for messages (its length said when cut)
std::string ShortText(const std::string& text);

// Loads a YAML file and applies `key.path=value` overrides (value parsed as YAML).
// Throws SceneError for a missing file, a syntax error, more than one document, a
// key that is not a plain name or appears twice in a map, or a malformed override.
SceneNode LoadSceneYaml(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace twin::engine
