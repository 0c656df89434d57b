// Reader of `modyn identify`'s data file.
#include "torque_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <map>

#include "cli_common.hpp"

namespace modyn::cli {
namespace {

struct Field {
  std::string text;
  int column = 1;  // 1-based character column of its first character
};

std::vector<Field> splitLine(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    size_t b = start, e = end;
    while (b < e && (line[b] == ' ' || line[b] == '\t')) ++b;
    while (e > b && (line[e - 1] == ' ' || line[e - 1] == '\t' || line[e - 1] == '\r')) --e;
    out.push_back({line.substr(b, e - b), static_cast<int>(b) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string joinList(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

TorqueCsv parseTorqueCsv(const std::string& text, const std::string& path,
                         const std::vector<std::string>& joints) {
  const auto fail = [&](int line, int column, const std::string& what) {
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     what);
  };
  std::vector<std::string> lines;
  for (size_t start = 0; start <= text.size();) {
    const size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  while (!lines.empty() && splitLine(lines.back()).size() == 1 &&
         splitLine(lines.back()).front().text.empty())
    lines.pop_back();
  if (lines.empty()) fail(1, 1, "empty file; expected a header line");
  const std::vector<Field> header = splitLine(lines.front());
  const int n = static_cast<int>(joints.size());
  // Column index of t and of q/v/a/tau of each joint (-1: absent).
  int t_col = -1;
  std::map<std::string, std::pair<int, int>> index;  // name -> (kind, joint)
  static constexpr const char* kKinds[4] = {"q_", "v_", "a_", "tau_"};
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 4; ++k) index[kKinds[k] + joints[static_cast<size_t>(j)]] = {k, j};
  std::vector<std::vector<int>> cols(4, std::vector<int>(static_cast<size_t>(n), -1));
  std::map<std::string, int> seen;
  for (size_t c = 0; c < header.size(); ++c) {
    const Field& f = header[c];
    if (seen.contains(f.text))
      fail(1, f.column,
           "column '" + f.text + "' appears twice (also column " +
               std::to_string(seen[f.text] + 1) + ")");
    seen[f.text] = static_cast<int>(c);
    if (f.text == "t") {
      t_col = static_cast<int>(c);
      continue;
    }
    const auto it = index.find(f.text);
    if (it == index.end())
      fail(1, f.column,
           "unknown column '" + f.text +
               "'; expected t, q_<joint>, v_<joint>, a_<joint>, tau_<joint> with the joints " +
               joinList(joints));
    cols[static_cast<size_t>(it->second.first)][static_cast<size_t>(it->second.second)] =
        static_cast<int>(c);
  }
  TorqueCsv out;
  bool any_derivative = false;
  for (int k = 1; k <= 2; ++k)
    for (int c : cols[static_cast<size_t>(k)]) any_derivative |= c >= 0;
  out.has_derivatives = any_derivative;
  const int end_column = static_cast<int>(lines.front().size()) + 1;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 4; ++k) {
      if (!any_derivative && (k == 1 || k == 2)) continue;
      if (cols[static_cast<size_t>(k)][static_cast<size_t>(j)] < 0)
        fail(1, end_column,
             "missing column '" + std::string(kKinds[k]) + joints[static_cast<size_t>(j)] +
                 "' (joint '" + joints[static_cast<size_t>(j)] + "'); " +
                 (any_derivative ? "with velocities, every joint needs q_, v_, a_ and tau_"
                                 : "every joint needs q_ and tau_ (and v_, a_, or a t column)"));
    }
  if (!any_derivative && t_col < 0)
    fail(1, end_column,
         "missing column 't': without v_ and a_ columns the velocities and accelerations are "
         "differentiated from q over t");
  for (size_t l = 1; l < lines.size(); ++l) {
    const int line = static_cast<int>(l) + 1;
    const std::vector<Field> fields = splitLine(lines[l]);
    if (fields.size() != header.size())
      fail(line,
           fields.size() > header.size() ? fields[header.size()].column
                                         : static_cast<int>(lines[l].size()) + 1,
           std::to_string(fields.size()) + " values; the header has " +
               std::to_string(header.size()) + " columns");
    std::vector<double> values(fields.size());
    for (size_t c = 0; c < fields.size(); ++c) {
      const Field& f = fields[c];
      const char* s = f.text.c_str();
      char* end = nullptr;
      const double x = f.text.empty() ? 0.0 : std::strtod(s, &end);
      if (f.text.empty() || end != s + f.text.size())
        fail(line, f.column, "'" + f.text + "' is not a number (column '" + header[c].text + "')");
      if (!std::isfinite(x))
        fail(line, f.column, "'" + f.text + "' is not finite (column '" + header[c].text + "')");
      values[c] = x;
    }
    TorqueSample s;
    s.q.resize(n);
    s.tau.resize(n);
    if (any_derivative) {
      s.v.resize(n);
      s.a.resize(n);
    }
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<size_t>(j);
      s.q(j) = values[static_cast<size_t>(cols[0][J])];
      s.tau(j) = values[static_cast<size_t>(cols[3][J])];
      if (any_derivative) {
        s.v(j) = values[static_cast<size_t>(cols[1][J])];
        s.a(j) = values[static_cast<size_t>(cols[2][J])];
      }
    }
    if (t_col >= 0) out.t.push_back(values[static_cast<size_t>(t_col)]);
    out.samples.push_back(std::move(s));
    out.lines.push_back(line);
  }
  out.last_line = static_cast<int>(lines.size());
  if (out.samples.empty()) fail(2, 1, "no data rows after the header");
  return out;
}

TorqueCsv readTorqueCsv(const std::string& path, const std::vector<std::string>& joints) {
  return parseTorqueCsv(readFile(path, "data file"), path, joints);
}

}  // namespace modyn::cli
