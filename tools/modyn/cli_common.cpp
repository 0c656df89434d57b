#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "modyn/errors.hpp"
#include "modyn/modular/assembly_file.hpp"

namespace modyn::cli {

std::string readFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read " + what + " '" + path + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("cannot open " + what + " '" + path + "': no such file or not readable");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError("error while reading " + what + " '" + path + "'");
  return s.str();
}

bool isAssemblyModel(const ModelOptions& options) {
  const std::string ext = std::filesystem::path(options.path).extension().string();
  if ((ext != ".yaml" && ext != ".yml") || !modular::isAssemblyFile(options.path)) return false;
  if (options.floating_base || options.strict_inertia)
    throw InputError(
        std::string(options.floating_base ? "--floating-base" : "--strict-inertia") +
        " is for model files; '" + options.path +
        "' is an assembly file (its base module is the fixed base, and the catalogue's "
        "inertias are always checked strictly)");
  return true;
}

std::unique_ptr<Manipulator> loadForCli(const ModelOptions& options) {
  // Check readability first so that a missing file gets the same message for
  // every model format.
  readFile(options.path, "model file");
  if (isAssemblyModel(options)) {
    // A modular assembly: its model is generated as `modyn info` and `modyn
    // assemble` do, from the catalogue its 'catalog' key names.
    std::unique_ptr<Manipulator> robot =
        modular::buildManipulator(loadModularInput(options.path, "").plan);
    for (const std::string& w : robot->model().warnings)
      std::cerr << "modyn: warning: " << options.path << ": " << w << "\n";
    return robot;
  }
  LoadOptions load;
  load.strict_inertia = options.strict_inertia;
  load.floating_base = options.floating_base;
  std::unique_ptr<Manipulator> robot;
  try {
    robot = loadModel(options.path, load);
  } catch (const ModelError& e) {
    // The readers place most model errors at "file:line: " already; the others
    // name the component, so add the file.
    const std::string what = e.what();
    if (what.rfind(options.path + ":", 0) == 0) throw InputError(what);
    throw InputError(options.path + ": invalid model: " + what);
  }
  for (const std::string& w : robot->model().warnings)
    std::cerr << "modyn: warning: " << options.path << ": " << w << "\n";
  return robot;
}

std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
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

VectorX parseNumberList(const std::string& text, int size, const std::string& what) {
  VectorX x(size);
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= size) {  // one entry too many: counted, so that n != size below
      ++n;
      break;
    }
    try {
      size_t used = 0;
      x(n) = std::stod(item, &used);
      if (item.find_first_not_of(" \t", used) != std::string::npos)
        throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(x(n)))
      throw InputError(what + ": entry " + std::to_string(n) + " is not finite");
    ++n;
  }
  if (n != size)
    throw InputError(what + " needs " + std::to_string(size) +
                     " comma-separated numbers (model order)");
  return x;
}

}  // namespace modyn::cli
