// The viewer page (include/modyn/io/viewer.hpp): the scene as JSON, put into
// the page that the build bundled (viewer_bundle.hpp). Numbers are written
// shortest-exact (std::to_chars), so the page reads back exactly the doubles
// modyn computed.
#include <charconv>
#include <fstream>

#include "modyn/errors.hpp"
#include "modyn/io/viewer.hpp"
#include "viewer_bundle.hpp"

namespace modyn {

namespace {

class Json {
 public:
  void num(double x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    s_.append(buf, r.ptr);
  }
  void numf(float x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    s_.append(buf, r.ptr);
  }
  // Strings with '<', '>' and '&' escaped: the JSON sits inside a <script>.
  void str(const std::string& t) {
    s_ += '"';
    for (const char c : t) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        s_ += '\\';
        s_ += c;
      } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
        static const char* hex = "0123456789abcdef";
        s_ += "\\u00";
        s_ += hex[u >> 4];
        s_ += hex[u & 15];
      } else {
        s_ += c;
      }
    }
    s_ += '"';
  }
  void key(const char* k) {
    sep();
    str(k);
    s_ += ':';
    fresh_ = true;
  }
  void open(char c) {
    sep();
    s_ += c;
    fresh_ = true;
  }
  void close(char c) {
    s_ += c;
    fresh_ = false;
  }
  // Before a value: a comma unless it is the first in its object or array.
  void sep() {
    if (!fresh_) s_ += ',';
    fresh_ = false;
  }
  void value(double x) {
    sep();
    num(x);
  }
  void value(const std::string& t) {
    sep();
    str(t);
  }
  void boolean(bool b) {
    sep();
    s_ += b ? "true" : "false";
  }
  // 12 numbers, column-major 3 x 4: R's columns, then p.
  void transformNumbers(const Transform& T) {
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) value(T.R(r, c));
    for (int r = 0; r < 3; ++r) value(T.p(r));
  }
  void transform(const Transform& T) {
    open('[');
    transformNumbers(T);
    close(']');
  }
  void vec(const Vector3& v) {
    open('[');
    for (int r = 0; r < 3; ++r) value(v(r));
    close(']');
  }
  void poses(const std::vector<Transform>& Ts) {
    for (const Transform& T : Ts) transformNumbers(T);
  }
  std::string& text() { return s_; }

 private:
  std::string s_;
  bool fresh_ = true;
};

const char* kindName(ViewerShape::Kind k) {
  switch (k) {
    case ViewerShape::Kind::Box:
      return "box";
    case ViewerShape::Kind::Cylinder:
      return "cylinder";
    case ViewerShape::Kind::Sphere:
      return "sphere";
    case ViewerShape::Kind::Capsule:
      return "capsule";
    case ViewerShape::Kind::Mesh:
      return "mesh";
  }
  return "box";
}

void writeShape(Json& j, const ViewerShape& s) {
  j.open('{');
  j.key("kind");
  j.value(std::string(kindName(s.kind)));
  j.key("visual");
  j.boolean(s.visual);
  j.key("T");
  j.transform(s.placement);
  switch (s.kind) {
    case ViewerShape::Kind::Box:
      j.key("size");
      j.vec(s.size);
      break;
    case ViewerShape::Kind::Cylinder:
      j.key("radius");
      j.value(s.size.x());
      j.key("length");
      j.value(s.size.z());
      break;
    case ViewerShape::Kind::Sphere:
      j.key("radius");
      j.value(s.size.x());
      break;
    case ViewerShape::Kind::Capsule:
      j.key("radius");
      j.value(s.size.x());
      j.key("end");
      j.vec(s.end);
      break;
    case ViewerShape::Kind::Mesh:
      j.key("scale");
      j.vec(s.scale);
      j.key("vertices");
      j.open('[');
      for (const float v : s.mesh.vertices) {
        j.sep();
        j.numf(v);
      }
      j.close(']');
      break;
  }
  j.close('}');
}

}  // namespace

std::string viewerSceneJson(const ViewerScene& scene) {
  Json j;
  j.open('{');
  j.key("format");
  j.value(std::string("modyn-viewer 1"));
  j.key("name");
  j.value(scene.name);
  j.key("loops");
  j.boolean(scene.loops);
  j.key("scale");
  j.value(scene.scale);
  j.key("bodies");
  j.open('[');
  for (std::size_t i = 0; i < scene.body_names.size(); ++i) {
    j.open('{');
    j.key("name");
    j.value(scene.body_names[i]);
    j.key("parent");
    j.value(scene.parent[i]);
    j.key("visual");
    j.boolean(scene.has_visuals[i] != 0);
    j.key("shapes");
    j.open('[');
    for (const ViewerShape& s : scene.shapes[i]) writeShape(j, s);
    j.close(']');
    j.close('}');
  }
  j.close(']');
  j.key("q");
  j.open('[');
  for (Eigen::Index k = 0; k < scene.q.size(); ++k) j.value(scene.q(k));
  j.close(']');
  j.key("base");
  j.open('[');
  j.poses(scene.base);
  j.close(']');
  j.key("base_local");
  j.open('[');
  j.poses(scene.base_local);
  j.close(']');
  j.key("frames");
  j.open('[');
  for (const ViewerScene::Frame& f : scene.frames) {
    j.open('{');
    j.key("name");
    j.value(f.name);
    j.key("body");
    j.value(f.body);
    j.key("T");
    j.transform(f.placement);
    j.close('}');
  }
  j.close(']');
  j.key("axes");
  j.open('[');
  for (const ViewerScene::Axis& a : scene.axes) {
    j.open('{');
    j.key("joint");
    j.value(a.joint);
    j.key("body");
    j.value(a.body);
    j.key("axis");
    j.vec(a.axis);
    j.key("prismatic");
    j.boolean(a.prismatic);
    j.close('}');
  }
  j.close(']');
  j.key("closures");
  j.open('[');
  for (const ViewerScene::Loop& l : scene.loops_drawn) {
    j.open('{');
    j.key("name");
    j.value(l.name);
    j.key("kind");
    j.value(l.kind);
    j.key("body_a");
    j.value(l.body_a);
    j.key("point_a");
    j.vec(l.point_a);
    j.key("body_b");
    j.value(l.body_b);
    j.key("point_b");
    j.vec(l.point_b);
    j.close('}');
  }
  j.close(']');
  j.key("sliders");
  j.open('[');
  for (const ViewerSlider& s : scene.sliders) {
    j.open('{');
    j.key("joint");
    j.value(s.joint);
    j.key("body");
    j.value(s.body);
    j.key("q_index");
    j.value(s.q_index);
    j.key("lower");
    j.value(s.lower);
    j.key("upper");
    j.value(s.upper);
    j.key("base");
    j.value(s.base);
    j.key("samples");
    j.value(s.samples);
    if (scene.loops) {
      j.key("closed");
      j.open('[');
      for (const char c : s.closed) j.value(c != 0 ? 1 : 0);
      j.close(']');
      j.key("world");  // per sample every body's pose; not closed: the base poses' place, zeros
      j.open('[');
      for (std::size_t k = 0; k < s.world.size(); ++k) {
        if (s.closed[k])
          j.poses(s.world[k]);
        else
          for (std::size_t n = 0; n < 12 * scene.base.size(); ++n) j.value(0.0);
      }
      j.close(']');
    } else {
      j.key("bodies");
      j.open('[');
      for (const int b : s.bodies) j.value(b);
      j.close(']');
      j.key("local");
      j.open('[');
      for (const std::vector<Transform>& l : s.local) j.poses(l);
      j.close(']');
    }
    j.close('}');
  }
  j.close(']');
  j.key("trajectory");
  if (scene.times.empty()) {
    j.sep();
    j.text() += "null";
  } else {
    j.open('{');
    j.key("t");
    j.open('[');
    for (const double t : scene.times) j.value(t);
    j.close(']');
    j.key("poses");
    j.open('[');
    for (const ViewerPoses& p : scene.trajectory) j.poses(p);
    j.close(']');
    j.close('}');
  }
  j.key("points");
  j.open('[');
  for (const Vector3& p : scene.points)
    for (int r = 0; r < 3; ++r) j.value(p(r));
  j.close(']');
  j.key("warnings");
  j.open('[');
  for (const std::string& w : scene.warnings) j.value(w);
  j.close(']');
  j.close('}');
  return std::move(j.text());
}

bool viewerAvailable() {
  return viewer_bundle::available();
}

std::string viewerHtml(const ViewerScene& scene) {
  return viewer_bundle::pageBefore() + viewerSceneJson(scene) + viewer_bundle::pageAfter();
}

void writeViewerHtml(const ViewerScene& scene, const std::string& path) {
  const std::string html = viewerHtml(scene);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("viewer: cannot write '" + path + "'");
  out << html;
  if (!out.flush()) throw Error("viewer: writing '" + path + "' failed");
}

void writeViewerHtml(const Model& model, const ViewerOptions& options, const std::string& path) {
  writeViewerHtml(buildViewerScene(model, options), path);
}

}  // namespace modyn
