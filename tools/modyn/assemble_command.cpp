// modyn assemble CATALOGUE ASSEMBLY --out MODEL.yaml|.urdf
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/modular/model_builder.hpp"

namespace modyn::cli {

ModularInput loadModularInput(const std::string& assembly_path, const std::string& catalogue_path) {
  readFile(assembly_path, "assembly file");
  ModularInput in;
  in.assembly = modular::loadAssembly(assembly_path);
  const std::string cat = !catalogue_path.empty() ? catalogue_path : in.assembly.catalog;
  if (cat.empty())
    throw InputError(
        assembly_path +
        ": the assembly names no catalogue (key 'catalog'); give one with --catalog FILE");
  readFile(cat, "catalogue file");
  in.catalogue = modular::loadCatalogue(cat);
  in.catalogue_path = cat;
  in.graph = modular::buildKinematicGraph(in.catalogue, in.assembly);
  in.plan = modular::planComponents(in.catalogue, in.assembly, in.graph);
  return in;
}

void runAssemble(const AssembleOptions& options, std::ostream& out) {
  const std::string ext = std::filesystem::path(options.out_path).extension().string();
  if (ext != ".yaml" && ext != ".yml" && ext != ".urdf")
    throw InputError("--out '" + options.out_path +
                     "': the extension must be .yaml, .yml or .urdf");
  const ModularInput in = loadModularInput(options.assembly_path, options.catalogue_path);
  const std::unique_ptr<Manipulator> robot = modular::buildManipulator(in.plan);
  const Model& m = robot->model();
  const std::string text = ext == ".urdf" ? toUrdf(m) : modular::toYaml(in.plan);
  std::ofstream file(options.out_path, std::ios::binary);
  if (!file) throw InputError("cannot open '" + options.out_path + "' for writing");
  file << text;
  file.close();
  if (!file) throw InputError("error while writing '" + options.out_path + "'");
  if (options.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    j["out"] = options.out_path;
    j["model"] = m.name;
    j["dof"] = m.nv;
    j["link_modules"] = in.assembly.rows();
    j["joint_modules"] = in.assembly.cols();
    j["catalogue"] = in.catalogue.name;
    j["joint_names"] = m.jointNamesInOrder();
    out << j.dump(2) << "\n";
    return;
  }
  out << "wrote " << options.out_path << ": model '" << m.name << "', " << m.nv << " dof, "
      << in.assembly.rows() << " link modules, " << in.assembly.cols()
      << " joint modules from catalogue '" << in.catalogue.name << "'\n";
}

}  // namespace modyn::cli
