// The golden Sunrise FRI datagrams of ../shared/fri/golden_position_mode.txt, read for the
// tests: one "label: hex" per line, '#' lines are comments. Not RT.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace concerto::test {

inline constexpr const char* kFriGoldenFile = "fri/golden_position_mode.txt";

using Bytes = std::vector<std::uint8_t>;

struct GoldenDatagram {
  std::string label;  // e.g. "monitor MONITORING_WAIT", "command reply COMMANDING_ACTIVE"
  Bytes bytes;

  [[nodiscard]] bool is_monitoring() const { return label.rfind("monitor ", 0) == 0; }
  [[nodiscard]] std::string session_state_name() const { return label.substr(label.rfind(' ') + 1); }
};

inline Bytes from_hex(const std::string& hex) {
  Bytes bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

inline std::vector<GoldenDatagram> read_golden(const std::filesystem::path& path) {
  std::vector<GoldenDatagram> datagrams;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string hex = line.substr(colon + 1);
    hex.erase(0, hex.find_first_not_of(' '));
    hex.erase(hex.find_last_not_of(" \r") + 1);
    datagrams.push_back({line.substr(0, colon), from_hex(hex)});
  }
  return datagrams;
}

inline std::vector<GoldenDatagram> golden_of_kind(const std::vector<GoldenDatagram>& all, bool monitoring) {
  std::vector<GoldenDatagram> selected;
  for (const GoldenDatagram& d : all) {
    if (d.is_monitoring() == monitoring) selected.push_back(d);
  }
  return selected;
}

}  // namespace concerto::test
