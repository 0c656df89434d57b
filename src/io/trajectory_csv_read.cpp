// The trajectory CSV reader (see include/modyn/io/trajectory_csv.hpp): the
// columns TrajectoryCsv writes, checked by name against the model.
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include "modyn/compile/model.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/trajectory_csv.hpp"

namespace modyn {

namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = line.find(',', b);
    std::string c = line.substr(b, e == std::string::npos ? std::string::npos : e - b);
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
    while (!c.empty() && c.front() == ' ') c.erase(0, 1);
    cells.push_back(std::move(c));
    if (e == std::string::npos) return cells;
    b = e + 1;
  }
}

}  // namespace

TrajectorySamples readTrajectoryCsv(const Model& model, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot read the trajectory file");
  // The names TrajectoryCsv writes: q_ columns are entries of q, the others skipped.
  std::map<std::string, int> q_column;  // name -> entry of q
  std::map<std::string, bool> known;
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    for (const char* prefix : {"q_", "v_", "a_", "tau_"}) {
      const bool is_q = std::string(prefix) == "q_";
      const int n = is_q ? model.nq_joint[i] : model.nv_joint[i];
      for (int k = 0; k < n; ++k) {
        std::string name(prefix);
        name += model.joint_names[i];
        if (n > 1) {
          name += '_';
          name += std::to_string(k);
        }
        known[name] = true;
        if (is_q) q_column[name] = model.idx_q[i] + k;
      }
    }
  }
  std::string line;
  if (!std::getline(in, line)) throw ParseError(path, 1, "empty file: expected a header row");
  const std::vector<std::string> header = splitCells(line);
  int t_col = -1;
  std::vector<int> target(header.size(), -1);  // entry of q per column, -1: skipped
  std::vector<char> seen(static_cast<std::size_t>(model.nq), 0);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h == "t") {
      t_col = static_cast<int>(c);
    } else if (auto it = q_column.find(h); it != q_column.end()) {
      target[c] = it->second;
      seen[static_cast<std::size_t>(it->second)] = 1;
    } else if (!known.contains(h)) {
      throw ParseError(path, 1,
                       "unknown column '" + h + "' (column " + std::to_string(c + 1) +
                           "): not t nor a q_, v_, a_ or tau_ column of model '" + model.name +
                           "'");
    }
  }
  if (t_col < 0) throw ParseError(path, 1, "no column 't'");
  for (auto& [name, k] : q_column)
    if (!seen[static_cast<std::size_t>(k)]) throw ParseError(path, 1, "no column '" + name + "'");

  TrajectorySamples out;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = splitCells(line);
    if (cells.size() != header.size())
      throw ParseError(
          path, row,
          std::to_string(cells.size()) + " cells, the header has " + std::to_string(header.size()));
    VectorX q(model.nq);
    double t = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (target[c] < 0 && static_cast<int>(c) != t_col) continue;
      double x = 0;
      const std::string& s = cells[c];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x))
        throw ParseError(path, row,
                         "column '" + header[c] + "': '" + s + "' is not a finite number");
      if (static_cast<int>(c) == t_col)
        t = x;
      else
        q(target[c]) = x;
    }
    if (!out.t.empty() && t < out.t.back())
      throw ParseError(
          path, row,
          "time " + cells[static_cast<std::size_t>(t_col)] + " is before the previous row's");
    out.t.push_back(t);
    out.q.push_back(std::move(q));
  }
  if (out.t.empty()) throw ParseError(path, row, "no data rows");
  return out;
}

}  // namespace modyn
