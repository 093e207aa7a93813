#pragma once
// The list of a test corpus: one case a line, "input<TAB>expected text", '#' lines and empty
// lines skipped (tests/scenes/bad/errors.txt, tests/scenes/gltf_hostile/cases.txt).
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace graspsim::test {

inline std::vector<std::pair<std::string, std::string>> read_corpus_list(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t tab = line.find('\t');
    out.emplace_back(line.substr(0, tab), tab == std::string::npos ? std::string() : line.substr(tab + 1));
  }
  return out;
}

}  // namespace graspsim::test
