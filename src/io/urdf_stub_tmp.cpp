// Temporary: replaced by the URDF reader/writer (io/urdf_*.cpp). Delete this file then.
#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"
namespace modyn {
std::unique_ptr<Manipulator> loadUrdf(const std::string& path, const UrdfOptions&) { throw ParseError(path, 0, "URDF import not built yet"); }
std::unique_ptr<Manipulator> loadUrdfString(const std::string&, const UrdfOptions&, const std::string& n) { throw ParseError(n, 0, "URDF import not built yet"); }
std::string toUrdf(const Model&) { throw Error("URDF export not built yet"); }
void saveUrdf(const Model&, const std::string&) { throw Error("URDF export not built yet"); }
}  // namespace modyn
