#include "cli_common.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "modyn/errors.hpp"

namespace modyn::cli {

std::string readFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read " + what + " '" + path + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + what + " '" + path + "': no such file or not readable");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError("error while reading " + what + " '" + path + "'");
  return s.str();
}

std::unique_ptr<Manipulator> loadForCli(const ModelOptions& options) {
  // Check readability first so that a missing file gets the same message for
  // every model format.
  readFile(options.path, "model file");
  LoadOptions load;
  load.strict_inertia = options.strict_inertia;
  load.floating_base = options.floating_base;
  std::unique_ptr<Manipulator> robot;
  try {
    robot = loadModel(options.path, load);
  } catch (const ModelError& e) {
    // ParseErrors already start with "file:line: "; model errors name the
    // component, so add the file.
    throw InputError(options.path + ": invalid model: " + e.what());
  }
  for (const std::string& w : robot->model().warnings)
    std::cerr << "modyn: warning: " << options.path << ": " << w << "\n";
  return robot;
}

void printTable(const std::vector<std::vector<std::string>>& rows, std::ostream& out) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  for (const auto& r : rows) {
    std::string line = " ";
    for (size_t c = 0; c < r.size(); ++c) {
      line += " ";
      line += r[c];
      if (c + 1 < r.size()) line += std::string(width[c] - r[c].size(), ' ');
    }
    out << line << "\n";
  }
}

}  // namespace modyn::cli
