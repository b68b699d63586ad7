// A bench's scene as each shard carries it to the merge (bench_meta.json): what the
// aggregates and report.md need of it, and the scene's identity by content. Shards run
// from checkouts at different paths, or on nodes without a shared file system, merge
// anywhere (the merge opens neither the scene nor its assets), and a shard of another
// scene is refused with the keys that differ.
//
// identity: the resolved configuration (SceneToJson, every default filled in and the
// overrides applied) and the rig's bodies (plant.bodies.file's content), with each file
// a key names (rig, meshes, wall texture, calibration, replayed traces) replaced by the
// SHA-256 of its bytes; sha256: the SHA-256 of identity's text.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace twin::engine {

struct BenchScene {
  std::string name;                 // the scene file's name, without its folder
  nlohmann::ordered_json resolved;  // as `twin validate` prints it
  nlohmann::ordered_json identity;
  std::string sha256;
  BenchConfig bench;
  double duration_s = 0;  // simulation.duration_s of the nominal runs
};

BenchScene DescribeBenchScene(const Scene& scene);

// {name, sha256, identity, resolved} as bench_meta.json holds them
nlohmann::ordered_json BenchSceneToJson(const BenchScene& s);
// Throws SceneError (located in `file`) where the bench section does not read back.
BenchScene BenchSceneFromJson(const nlohmann::json& j, const std::string& file);

// The first `max` differences between two identities, each "key: A here, B there"
// (for a file: "key: another file's content"), the scene's keys in alphabetical order,
// then the rig's ("rig.cart.mass_kg").
std::vector<std::string> IdentityDifferences(const nlohmann::json& here, const nlohmann::json& there,
                                             size_t max = 4);

// lower-case hex SHA-256 of `bytes`
std::string Sha256Hex(const std::string& bytes);

}  // namespace twin::engine
