// The <visual> geometry of a URDF file for the viewer (include/modyn/io/viewer.hpp).
// The model's URDF reader ignores visuals (neither kinematics nor dynamics);
// this reads only them. A mesh that cannot be drawn is a warning, not an error:
// the link then keeps the geometry derived from its joints and inertia.
#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"
#include "text_file.hpp"

namespace modyn {

namespace {

using tinyxml2::XMLElement;

class VisualReader {
 public:
  VisualReader(std::string path, std::vector<std::string>& warnings)
      : path_(std::move(path)), warnings_(warnings) {}

  std::vector<UrdfVisual> read() {
    const std::string xml = io::readTextFile(path_);
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
      throw ParseError(path_, std::max(1, doc.ErrorLineNum()), "malformed XML");
    const XMLElement* robot = doc.RootElement();
    std::vector<UrdfVisual> out;
    if (robot == nullptr) return out;
    for (const XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
         link = link->NextSiblingElement("link")) {
      const char* name = link->Attribute("name");
      if (name == nullptr) continue;  // the model reader has rejected such a file already
      for (const XMLElement* v = link->FirstChildElement("visual"); v != nullptr;
           v = v->NextSiblingElement("visual")) {
        ViewerShape shape;
        if (readVisual(*v, name, shape)) out.push_back({name, std::move(shape)});
      }
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const XMLElement& e, const std::string& what) const {
    throw ParseError(path_, e.GetLineNum(), what);
  }
  std::vector<double> numbers(const XMLElement& e, const char* attribute, std::size_t count,
                              const std::vector<double>& fallback) const {
    const char* text = e.Attribute(attribute);
    if (text == nullptr) {
      if (fallback.empty())
        fail(e, std::string("<") + e.Name() + "> has no '" + attribute + "' attribute");
      return fallback;
    }
    std::istringstream in(text);
    std::vector<double> x;
    std::string word;
    while (in >> word) {
      double d = 0;
      const auto r = std::from_chars(word.data(), word.data() + word.size(), d);
      if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !std::isfinite(d))
        fail(e, std::string("<") + e.Name() + "> '" + attribute + "': '" + word +
                    "' is not a finite number");
      x.push_back(d);
    }
    if (x.size() != count)
      fail(e, std::string("<") + e.Name() + "> '" + attribute + "' has " +
                  std::to_string(x.size()) + " numbers, expected " + std::to_string(count));
    return x;
  }

  // Resolves a mesh file name: relative to the URDF's folder; package://PKG/rest
  // is looked for as rest and PKG/rest there and one folder up.
  std::string resolve(const std::string& name) const {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(path_).parent_path();
    std::vector<fs::path> candidates;
    if (name.rfind("package://", 0) == 0) {
      const std::string rest = name.substr(10);
      const std::size_t slash = rest.find('/');
      const std::string inner = slash == std::string::npos ? rest : rest.substr(slash + 1);
      candidates = {dir / inner, dir / rest, dir.parent_path() / rest, dir.parent_path() / inner};
    } else if (name.rfind("file://", 0) == 0) {
      candidates = {fs::path(name.substr(7))};
    } else {
      const fs::path p(name);
      candidates = {p.is_absolute() ? p : dir / p};
    }
    for (const fs::path& c : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(c, ec)) return c.string();
    }
    return {};
  }

  bool readVisual(const XMLElement& v, const std::string& link, ViewerShape& shape) {
    shape.visual = true;
    if (const XMLElement* o = v.FirstChildElement("origin")) {
      const std::vector<double> xyz = numbers(*o, "xyz", 3, {0, 0, 0});
      const std::vector<double> rpy = numbers(*o, "rpy", 3, {0, 0, 0});
      shape.placement =
          Transform::FromXyzRpy(Vector3(xyz[0], xyz[1], xyz[2]), Vector3(rpy[0], rpy[1], rpy[2]));
    }
    const XMLElement* g = v.FirstChildElement("geometry");
    const XMLElement* e = g != nullptr ? g->FirstChildElement() : nullptr;
    if (e == nullptr) fail(v, "<visual> of link '" + link + "' has no <geometry> shape");
    const std::string kind = e->Name();
    if (kind == "box") {
      const std::vector<double> s = numbers(*e, "size", 3, {});
      shape.kind = ViewerShape::Kind::Box;
      shape.size = Vector3(s[0], s[1], s[2]);
    } else if (kind == "cylinder") {
      shape.kind = ViewerShape::Kind::Cylinder;
      shape.size = Vector3(numbers(*e, "radius", 1, {})[0], 0, numbers(*e, "length", 1, {})[0]);
    } else if (kind == "sphere") {
      shape.kind = ViewerShape::Kind::Sphere;
      shape.size = Vector3(numbers(*e, "radius", 1, {})[0], 0, 0);
    } else if (kind == "mesh") {
      const char* file = e->Attribute("filename");
      if (file == nullptr) fail(*e, "<mesh> of link '" + link + "' has no 'filename'");
      const std::vector<double> s = numbers(*e, "scale", 3, {1, 1, 1});
      shape.kind = ViewerShape::Kind::Mesh;
      shape.scale = Vector3(s[0], s[1], s[2]);
      const std::string where = path_ + ":" + std::to_string(e->GetLineNum()) + ": link '" + link +
                                "': mesh '" + file + "'";
      const std::string resolved = resolve(file);
      if (resolved.empty()) {
        warnings_.push_back(where +
                            " not found; the link is drawn from its joints and inertia instead");
        return false;
      }
      try {
        shape.mesh = readMesh(resolved);
      } catch (const Error& err) {
        warnings_.push_back(where + ": " + err.what() +
                            "; the link is drawn from its joints and inertia instead");
        return false;
      }
    } else {
      fail(*e, "<geometry> of link '" + link + "': unknown shape <" + kind + ">");
    }
    return true;
  }

  std::string path_;
  std::vector<std::string>& warnings_;
};

}  // namespace

std::vector<UrdfVisual> readUrdfVisuals(const std::string& urdf_path,
                                        std::vector<std::string>& warnings) {
  return VisualReader(urdf_path, warnings).read();
}

}  // namespace modyn
