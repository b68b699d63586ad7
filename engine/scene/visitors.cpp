#include "engine/scene/visitors.h"

#include <cmath>
#include <limits>

namespace twin::engine {
namespace {

std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "must be > 0", "must lie in [0, 1]"
std::string Must(core::Range r) {
  const bool bounded = !std::isinf(r.lo) && !std::isinf(r.hi);
  return (bounded ? "must lie " : "must be ") + r.Describe();
}

void CheckRange(const SceneNode& n, double v, core::Range r) {
  if (!r.Contains(v)) n.Fail(Must(r) + " (got " + Format(v) + ")");
}

long long ReadInteger(const SceneNode& n, core::Range r) {
  const long long v = n.AsInt();
  if (!r.Contains(static_cast<double>(v)))
    n.Fail("must be an integer " + r.Describe() + " (got " + std::to_string(v) + ")");
  return v;
}

}  // namespace

void YamlReader::FailAt(const SceneNode& node, const std::string& key, const std::string& message) {
  if (key.empty()) node.Fail(message);
  // walk the dotted path as far as the file has it
  SceneNode at = node;
  size_t begin = 0;
  while (begin < key.size()) {
    const size_t dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (!at.IsMap() || !at.Has(part)) break;
    at = at.Child(part);
    begin = dot == std::string::npos ? key.size() : dot + 1;
  }
  const std::string full = node.path().empty() ? key : node.path() + "." + key;
  at.FailFor(full, message);
}

void YamlReader::Path(const char* key, std::string& value, const char*) {
  const SceneNode n = node_.Child(key);
  std::filesystem::path p = n.AsString();
  if (p.empty()) n.Fail("expected a file path");
  if (p.is_relative() && !ctx_.scene_dir.empty()) p = std::filesystem::path(ctx_.scene_dir) / p;
  value = std::filesystem::absolute(p).lexically_normal().string();
  // every input file a scene or an asset names is checked here, at its key: a missing
  // file, a directory, a symlink loop or an unreadable path gets its located error
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(value, ec);
  if (ec) n.Fail(value + ": cannot open the file: " + ec.message());
  if (st.type() == std::filesystem::file_type::not_found) n.Fail(value + ": cannot open the file: it does not exist");
  if (st.type() != std::filesystem::file_type::regular) n.Fail(value + ": cannot open the file: not a regular file");
}

void YamlReader::Read(const SceneNode& n, double& v, core::Range r) {
  v = n.AsDouble();
  CheckRange(n, v, r);
}

void YamlReader::Read(const SceneNode& n, int& v, core::Range r) {
  const core::Range within{std::max(r.lo, double(std::numeric_limits<int>::min())),
                           std::min(r.hi, double(std::numeric_limits<int>::max())), r.lo_open, r.hi_open};
  v = static_cast<int>(ReadInteger(n, within));
}

void YamlReader::Read(const SceneNode& n, std::uint64_t& v, core::Range r) {
  const core::Range within{std::max(r.lo, 0.0), r.hi, r.lo_open, r.hi_open};
  v = static_cast<std::uint64_t>(ReadInteger(n, within));
}

void YamlReader::Read(const SceneNode& n, bool& v, core::Range) { v = n.AsBool(); }

void YamlReader::Read(const SceneNode& n, std::string& v, core::Range) { v = n.AsString(); }

void YamlReader::Read(const SceneNode& n, std::vector<double>& v, core::Range r) {
  // a single number is a list of one
  if (n.IsScalar()) {
    v = {n.AsDouble()};
    CheckRange(n, v[0], r);
    return;
  }
  v = n.AsDoubleList();
  for (size_t i = 0; i < v.size(); ++i) CheckRange(n.At(i), v[i], r);
}

void YamlReader::Read(const SceneNode& n, std::vector<std::string>& v, core::Range) {
  if (!n.IsSequence()) n.Fail("expected a list of names");
  v.clear();
  for (size_t i = 0; i < n.size(); ++i) v.push_back(n.At(i).AsString());
}

void YamlReader::Read(const SceneNode& n, std::array<double, 3>& v, core::Range) {
  const std::vector<double> list = n.AsDoubleList();
  if (list.size() != 3) n.Fail("expected [x, y, z] in metres");
  v = {list[0], list[1], list[2]};
}

void YamlReader::Read(const SceneNode& n, Eigen::MatrixXd& v, core::Range) { v = n.AsMatrix(); }

void YamlReader::Read(const SceneNode& n, Poles& v, core::Range) {
  if (!n.IsSequence()) n.Fail("expected a list of poles");
  v.clear();
  for (size_t i = 0; i < n.size(); ++i) {
    const SceneNode e = n.At(i);
    if (e.IsSequence()) {
      const std::vector<double> p = e.AsDoubleList();
      if (p.size() != 2) e.Fail("a complex pole is written [real, imag]");
      v.emplace_back(p[0], p[1]);
    } else {
      v.emplace_back(e.AsDouble(), 0.0);
    }
  }
}

nlohmann::json MatrixToJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::ordered_json JsonWriter::Value(const Poles& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const std::complex<double>& p : v) {
    if (p.imag() == 0.0) {
      out.push_back(p.real());
    } else {
      out.push_back({p.real(), p.imag()});
    }
  }
  return out;
}

std::string WrapItem(const std::string& text) {
  constexpr size_t kDocColumns = 120;  // docs/ lines (tests/docs_line_length.py)
  auto columns = [](const std::string& s) {
    size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  std::string out, line;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    start = end + 1;
    if (word.empty()) continue;
    if (!line.empty() && columns(line) + 1 + columns(word) > kDocColumns) {
      out += line + "\n";
      line = "  " + word;
    } else {
      line += (line.empty() ? "" : " ") + word;
    }
  }
  return out + line + "\n";
}

}  // namespace twin::engine
