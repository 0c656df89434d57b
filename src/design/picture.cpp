// The SVG line drawing of a designed robot (docs/design.md#output).
#include "modyn/design/picture.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <sstream>

#include "design/indexed_name.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/modular/model_builder.hpp"

namespace modyn::design {

namespace {

// The frames along the chain, base to tool point.
std::vector<int> chainFrames(const Model& m, const Candidate& c) {
  std::vector<std::string> names = {"base", "base.p1"};
  for (int k = 1; k <= c.dof(); ++k) {
    const std::string j = indexedName("j", k);
    names.push_back(j + "_mount");
    names.push_back(j + "_output");
    if (k < c.dof()) {
      const std::string l = indexedName("l", k);
      names.push_back(l);
      names.push_back(l + ".p" + std::to_string(c.links[static_cast<size_t>(k - 1)].out_port));
    }
  }
  names.emplace_back("tool_mount");
  names.emplace_back("tool");
  std::vector<int> out;
  out.reserve(names.size());
  for (const std::string& n : names) out.push_back(m.frameId(n));
  return out;
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                          "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string designSvg(const SearchSpace& space, const Task& task, const Candidate& c,
                      const std::vector<PoseResult>& poses, const std::string& title) {
  const std::unique_ptr<Manipulator> robot =
      modular::assemble(*space.catalogue, toAssembly(space, c));
  const Model& m = robot->model();
  Data d(m);
  const std::vector<int> frames = chainFrames(m, c);
  // World points: the chain at each pose, the targets, the obstacles' corners.
  std::vector<std::vector<Vector3>> chains;
  for (const PoseResult& p : poses) {
    if (p.q.size() != m.nq) continue;
    forwardKinematics(m, d, p.q);
    updateFramePlacements(m, d);
    std::vector<Vector3> pts;
    pts.reserve(frames.size());
    for (int f : frames)
      pts.emplace_back(task.base_placement.R * d.oMf[static_cast<size_t>(f)].p +
                       task.base_placement.p);
    chains.push_back(pts);
  }
  std::vector<std::array<Vector3, 8>> boxes;
  for (const ObstacleBox& b : task.obstacles) {
    std::array<Vector3, 8> corners;
    for (int i = 0; i < 8; ++i) {
      const Vector3 s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
      corners[static_cast<size_t>(i)] = b.center + b.R * s.cwiseProduct(b.size);
    }
    boxes.push_back(corners);
  }
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const auto grow = [&](const Vector3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& ch : chains)
    for (const Vector3& p : ch) grow(p);
  for (const TaskPose& p : task.poses) grow(p.pose.p);
  for (const auto& b : boxes)
    for (const Vector3& p : b) grow(p);
  grow(Vector3::Zero());
  const double span = std::max((hi - lo).maxCoeff(), 0.1) * 1.1;
  const Vector3 mid = 0.5 * (lo + hi);
  const double W = 360, M = 20;
  std::ostringstream s;
  s.precision(5);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << 2 * W + 3 * M << "\" height=\""
    << W + 3 * M
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n"
    << "<text x=\"" << M << "\" y=\"14\">" << title << "</text>\n";
  // View v: 0 side (x right, z up), 1 top (x right, y up).
  for (int v = 0; v < 2; ++v) {
    const double ox = M + v * (W + M), oy = 2 * M;
    const int vert = v == 0 ? 2 : 1;
    const auto X = [&](const Vector3& p) { return ox + W / 2 + (p.x() - mid.x()) / span * W; };
    const auto Y = [&](const Vector3& p) { return oy + W / 2 - (p(vert) - mid(vert)) / span * W; };
    s << "<rect x=\"" << ox << "\" y=\"" << oy << "\" width=\"" << W << "\" height=\"" << W
      << "\" fill=\"none\" stroke=\"#999\"/>\n<text x=\"" << ox + 4 << "\" y=\"" << oy + 14 << "\">"
      << (v == 0 ? "side view (x, z)" : "top view (x, y)") << "</text>\n";
    for (const auto& b : boxes)
      for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
          if (!(i & bit))
            s << "<line x1=\"" << X(b[static_cast<size_t>(i)]) << "\" y1=\""
              << Y(b[static_cast<size_t>(i)]) << "\" x2=\"" << X(b[static_cast<size_t>(i | bit)])
              << "\" y2=\"" << Y(b[static_cast<size_t>(i | bit)]) << "\" stroke=\"#bbb\"/>\n";
    for (size_t k = 0; k < chains.size(); ++k) {
      s << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << kColours[k % 8]
        << "\" points=\"";
      for (const Vector3& p : chains[k]) s << X(p) << ',' << Y(p) << ' ';
      s << "\"/>\n";
    }
    for (size_t k = 0; k < task.poses.size(); ++k) {
      const Vector3& p = task.poses[k].pose.p;
      s << "<circle cx=\"" << X(p) << "\" cy=\"" << Y(p)
        << "\" r=\"4\" fill=\"none\" stroke=\"black\"/>"
        << "<text x=\"" << X(p) + 5 << "\" y=\"" << Y(p) - 5 << "\">" << k + 1 << "</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace modyn::design
