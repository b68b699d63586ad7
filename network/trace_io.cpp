#include "network/trace_io.h"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

namespace twin::network {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) {
    const size_t a = cell.find_first_not_of(" \t\r");
    const size_t b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// the whole cell as a number, or nothing
template <typename T>
std::optional<T> ParseWhole(const std::string& text, T (*parse)(const std::string&, size_t*)) {
  size_t used = 0;
  try {
    const T v = parse(text, &used);
    if (used == text.size() && used > 0) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

long long ParseInt(const std::string& s, size_t* used) { return std::stoll(s, used); }
double ParseDouble(const std::string& s, size_t* used) { return std::stod(s, used); }

}  // namespace

TraceCsvWriter::TraceCsvWriter(std::ostream& out) : out_(out) { out_ << "channel,k,delay_s\n"; }

void TraceCsvWriter::Row(const std::string& channel, std::int64_t k, const TraceEntry& e) {
  out_ << channel << ',' << k << ',';
  if (e.lost) {
    out_ << "lost\n";
    return;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%" PRId64 ".%09" PRId64, e.delay_ns / 1'000'000'000, e.delay_ns % 1'000'000'000);
  out_ << buf << '\n';
}

void WriteTraceCsv(std::ostream& out, const std::vector<NamedTrace>& traces) {
  TraceCsvWriter writer(out);
  for (const NamedTrace& t : traces) {
    for (const auto& [k, e] : *t.trace) writer.Row(t.channel, k, e);
  }
}

Trace ReadTraceCsv(const std::string& path, const std::string& channel, std::int64_t last_k) {
  std::ifstream in(path);
  if (!in) throw NetworkError(path + ": cannot open the trace file");
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) -> void {
    throw NetworkError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  bool has_channel = false;
  Trace trace;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (line_no == 1) {
      if (cells == std::vector<std::string>{"channel", "k", "delay_s"}) {
        has_channel = true;
      } else if (cells != std::vector<std::string>{"k", "delay_s"}) {
        fail("expected the header 'channel,k,delay_s' or 'k,delay_s'");
      }
      continue;
    }
    const size_t want = has_channel ? 3 : 2;
    if (cells.size() != want)
      fail("expected " + std::to_string(want) + " columns, got " + std::to_string(cells.size()));
    if (has_channel && cells[0] != channel) continue;
    const std::string& k_text = cells[want - 2];
    const std::string& d_text = cells[want - 1];
    const std::optional<long long> k = ParseWhole(k_text, ParseInt);
    if (!k) fail("k must be an integer, got '" + k_text + "'");
    TraceEntry e;
    if (d_text == "lost") {
      e.lost = true;
    } else {
      const std::optional<double> d = ParseWhole(d_text, ParseDouble);
      if (!d) fail("delay_s must be a number of seconds or 'lost', got '" + d_text + "'");
      if (!(*d >= 0.0)) fail("delay_s must be ≥ 0, got " + d_text);
      if (!(*d <= kMaxTraceDelayS)) fail("delay_s must be at most " + FormatNumber(kMaxTraceDelayS) + " s, got " + d_text);
      e.delay_ns = SecondsToTicks(*d);
    }
    if (*k <= last_k && !trace.emplace(*k, e).second) fail("packet k = " + std::to_string(*k) + " appears twice");
  }
  if (line_no == 0) throw NetworkError(path + ": the trace file is empty");
  if (trace.empty()) {
    throw NetworkError(path + ": no rows for channel '" + channel + "'" +
                       (last_k < std::numeric_limits<std::int64_t>::max() ? " up to k = " + std::to_string(last_k) : ""));
  }
  return trace;
}

}  // namespace twin::network
