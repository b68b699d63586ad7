#include "engine/bench/bench_scene.h"

#include <openssl/evp.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>

#include "engine/scene/scene_yaml.h"

namespace twin::engine {
namespace {

using Digest = std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)>;

Digest NewDigest() {
  Digest ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 is not available from OpenSSL");
  return ctx;
}

std::string Hex(Digest& ctx) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx.get(), md.data(), &n);
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) out += {kHex[md[i] >> 4], kHex[md[i] & 15]};
  return out;
}

// a file's SHA-256, read in pieces (a replayed trace may be large)
std::string FileSha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  Digest ctx = NewDigest();
  std::array<char, 1 << 16> buffer{};
  while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0)
    EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<size_t>(in.gcount()));
  return "sha256:" + Hex(ctx);
}

// every path a visitor's Path field wrote (key "file") replaced by its content's digest
void HashFiles(nlohmann::ordered_json& j) {
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) {
      if (key == "file" && value.is_string()) {
        value = FileSha256(value.get<std::string>());
      } else {
        HashFiles(value);
      }
    }
  } else if (j.is_array()) {
    for (auto& value : j) HashFiles(value);
  }
}

std::string Short(const nlohmann::json& v) {
  std::string text = v.dump();
  return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

void Differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& path, size_t max,
                 std::vector<std::string>& out) {
  if (out.size() >= max || a == b) return;
  const std::string at = path.empty() ? "the scene" : path;
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b.contains(key)) {
        if (out.size() < max) out.push_back(sub + ": set here, absent there");
      } else {
        Differences(value, b[key], sub, max, out);
      }
    }
    for (const auto& [key, value] : b.items())
      if (!a.contains(key) && out.size() < max) out.push_back((path.empty() ? key : path + "." + key) + ": absent here, set there");
    return;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t i = 0; i < a.size(); ++i) Differences(a[i], b[i], path + "[" + std::to_string(i) + "]", max, out);
    return;
  }
  const bool file = path.size() >= 4 && path.compare(path.size() - 4, 4, "file") == 0;
  out.push_back(at + (file ? ": another file's content" : ": " + Short(a) + " here, " + Short(b) + " there"));
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  Digest ctx = NewDigest();
  EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size());
  return Hex(ctx);
}

BenchScene DescribeBenchScene(const Scene& scene) {
  BenchScene s;
  s.name = std::filesystem::path(scene.file).filename().string();
  s.resolved = SceneToJson(scene);
  s.identity = {{"scene", s.resolved}, {"rig", JsonWriter::Write(scene.vision.geometry)}};
  HashFiles(s.identity);
  s.sha256 = Sha256Hex(s.identity.dump());
  s.bench = scene.bench;
  s.duration_s = scene.simulation.duration_s;
  return s;
}

nlohmann::ordered_json BenchSceneToJson(const BenchScene& s) {
  return {{"name", s.name}, {"sha256", s.sha256}, {"identity", s.identity}, {"resolved", s.resolved}};
}

BenchScene BenchSceneFromJson(const nlohmann::json& j, const std::string& file) {
  BenchScene s;
  s.name = j.at("name").get<std::string>();
  s.sha256 = j.at("sha256").get<std::string>();
  s.identity = j.at("identity");
  s.resolved = j.at("resolved");
  s.duration_s = s.resolved.at("simulation").at("duration_s").get<double>();
  auto source = std::make_shared<SceneSource>();
  source->file = file;
  const SceneNode bench(YAML::Load(s.resolved.at("bench").dump()), source, "bench");
  YamlReader::ReadStruct(bench, s.bench, ReadContext{});
  return s;
}

std::vector<std::string> IdentityDifferences(const nlohmann::json& here, const nlohmann::json& there, size_t max) {
  std::vector<std::string> out;
  // the scene's keys as a scene file writes them; the rig's under "rig."
  if (here.contains("scene") && there.contains("scene")) {
    Differences(here["scene"], there["scene"], "", max, out);
    Differences(here.value("rig", nlohmann::json()), there.value("rig", nlohmann::json()), "rig", max, out);
  } else {
    Differences(here, there, "", max, out);
  }
  return out;
}

}  // namespace twin::engine
