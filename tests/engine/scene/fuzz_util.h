// What the seeded mutation drivers share (scene_fuzz_test.cpp, asset_fuzz_test.cpp):
// line edits of YAML text, and the outcome classes they count.
#pragma once

#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/random.h"

namespace twin::engine::fuzz {

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

inline size_t Pick(core::Rng& rng, size_t n) { return static_cast<size_t>(rng.Next() % n); }

// replaces the value after the first ':' of a line
inline std::string WithValue(const std::string& line, const std::string& value) {
  const size_t colon = line.find(':');
  return colon == std::string::npos ? line + ": " + value : line.substr(0, colon + 1) + " " + value;
}

// one to three edits of a YAML text: deleted lines, values of another type, extreme
// numbers, duplicate keys, truncation, bad indentation, aliases, stray characters
inline std::string Mutate(const std::string& scene, core::Rng& rng) {
  static const char* kTypes[] = {"[1, 2]", "{a: 1}", "abc", "", "null", "true", "[]", "{}", "[[1], [2, 3]]", "'0.1'"};
  static const char* kNumbers[] = {
      "1e308", "-1e308", "0",    "-1",        "1e-320", "nan", ".inf", "-.inf", "9223372036854775807",
      "1e10",  "-0.0",   "1e-9", "123456789", "0x10"};
  std::vector<std::string> lines = Lines(scene);
  const int edits = 1 + static_cast<int>(Pick(rng, 3));
  for (int e = 0; e < edits && !lines.empty(); ++e) {
    const size_t i = Pick(rng, lines.size());
    switch (Pick(rng, 9)) {
      case 0: lines.erase(lines.begin() + static_cast<long>(i)); break;
      case 1: lines[i] = WithValue(lines[i], kTypes[Pick(rng, std::size(kTypes))]); break;
      case 2:
      case 3: lines[i] = WithValue(lines[i], kNumbers[Pick(rng, std::size(kNumbers))]); break;
      case 4: lines.insert(lines.begin() + static_cast<long>(i), lines[i]); break;  // a duplicate key
      case 5: {
        std::string text = Join(lines);
        return text.substr(0, Pick(rng, text.size() + 1));  // truncated
      }
      case 6:
        lines[i] = (Pick(rng, 2) ? std::string(1 + Pick(rng, 3), ' ') + lines[i]
                                 : lines[i].substr(std::min<size_t>(lines[i].size(), 1)));
        break;
      case 7: lines[i] = Pick(rng, 2) ? WithValue(lines[i], "*nowhere") : lines[i] + " &anchor"; break;
      case 8: lines[i].insert(Pick(rng, lines[i].size() + 1), 1, "{}[],:&*#!|>'\"%@`\t"[Pick(rng, 19)]); break;
    }
  }
  return Join(lines);
}

// prints each outcome class with its count; returns the number of mutants counted
inline int PrintOutcomes(const std::map<std::string, int>& outcomes) {
  int total = 0;
  for (const auto& [what, count] : outcomes) {
    std::cout << "  " << what << ": " << count << "\n";
    total += count;
  }
  return total;
}

inline bool Located(const std::string& what, const std::string& file) {
  return std::regex_search(what, std::regex(std::regex_replace(file, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                                            R"(:[0-9]+(:[0-9]+)?: |--set [A-Za-z0-9_.\[\]]+: )"));
}

}  // namespace twin::engine::fuzz
