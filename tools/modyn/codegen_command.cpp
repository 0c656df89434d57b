// modyn codegen MODEL --out DIR [--functions LIST] [--prefix P] [--frame F]: C99 for the
// model (modyn/codegen/codegen.hpp), DIR/PREFIX.h and DIR/PREFIX.c.
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "modyn/codegen/codegen.hpp"

namespace modyn::cli {

void runCodegen(const CodegenCommandOptions& options, std::ostream& out) {
  const std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  CodegenOptions o;
  o.prefix = options.prefix;
  o.frame = options.frame;
  o.functions.clear();
  std::stringstream list(options.functions);
  for (std::string f; std::getline(list, f, ',');)
    if (!f.empty()) o.functions.push_back(f);
  const GeneratedCode code = generateC(robot->model(), o);
  const std::vector<std::string> paths = writeGeneratedC(code, options.out_dir);
  if (options.json) {
    nlohmann::ordered_json j;
    j["header"] = paths[0];
    j["source"] = paths[1];
    j["prefix"] = code.prefix;
    j["nq"] = robot->model().nq;
    j["nv"] = robot->model().nv;
    j["functions"] = nlohmann::json::array();
    for (const GeneratedFunction& f : code.functions)
      j["functions"].push_back({{"name", f.name},
                                {"signature", f.signature},
                                {"operations", f.operations},
                                {"transcendentals", f.transcendentals}});
    out << j.dump() << "\n";
    return;
  }
  out << "wrote " << paths[0] << " and " << paths[1] << ":\n";
  for (const GeneratedFunction& f : code.functions)
    out << "  " << f.signature << "  (" << f.operations << " operations, " << f.transcendentals
        << " sin/cos/sqrt)\n";
}

}  // namespace modyn::cli
