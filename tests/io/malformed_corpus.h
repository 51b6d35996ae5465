#pragma once
// The malformed-input corpus in tests/data/malformed/manifest.tsv, shared by
// tests/io (library errors) and tests/apps (CLI messages and exit codes).
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace regionmill::test {

struct MalformedCase {
  std::string kind;    ///< "model", "points" or "classify"
  std::string file;    ///< full path
  std::string place;   ///< expected InputError::place()
  std::string detail;  ///< expected substring of InputError::detail()
};

inline std::string malformed_dir() {
  return REGIONMILL_SOURCE_DIR "/tests/data/malformed";
}

inline std::vector<MalformedCase> malformed_corpus() {
  std::ifstream in(malformed_dir() + "/manifest.tsv");
  if (!in) throw std::runtime_error("cannot open the malformed-input manifest");
  std::vector<MalformedCase> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, '\t')) f.push_back(field);
    if (f.size() != 4) throw std::runtime_error("bad manifest line: " + line);
    cases.push_back({f[0], malformed_dir() + "/" + f[1], f[2], f[3]});
  }
  return cases;
}

}  // namespace regionmill::test
