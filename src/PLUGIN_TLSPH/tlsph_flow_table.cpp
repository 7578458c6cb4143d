/* ----------------------------------------------------------------------
   TLSPH plugin: tabulated flow stress (see tlsph_flow_table.h)
------------------------------------------------------------------------- */

#include "tlsph_flow_table.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace TLSPH {

static std::string trim(const std::string &s)
{
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

static std::vector<std::string> fields(const std::string &line)
{
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  return out;
}

FlowTable FlowTable::parse_csv(const std::string &text, const std::string &name)
{
  auto fail = [&](int line, const std::string &what) {
    throw std::runtime_error("flow stress table '" + name + "'" +
                             (line > 0 ? " line " + std::to_string(line) : "") + ": " + what);
  };
  const char *column_names[4] = {"strain", "strain_rate", "temperature", "flow_stress"};
  int col[4] = {-1, -1, -1, -1};    // the CSV column of each, -1 absent
  int ncol = 0;
  std::vector<std::array<double, 4>> rows;
  std::vector<int> row_line;
  std::stringstream in(text);
  std::string raw;
  for (int line = 1; std::getline(in, raw); line++) {
    const std::string s = trim(raw.substr(0, raw.find('#')));
    if (s.empty()) continue;
    const std::vector<std::string> f = fields(s);
    if (ncol == 0) {    // the header
      ncol = f.size();
      for (int c = 0; c < ncol; c++) {
        std::string key = f[c];
        std::transform(key.begin(), key.end(), key.begin(), ::tolower);
        int k = 0;
        while (k < 4 && key != column_names[k]) k++;
        if (k == 4)
          fail(line, "unknown column '" + f[c] +
                         "'; expected strain, strain_rate, temperature and flow_stress");
        if (col[k] >= 0) fail(line, "column '" + f[c] + "' given twice");
        col[k] = c;
      }
      if (col[0] < 0 || col[3] < 0)
        fail(line, "the header must name the columns strain and flow_stress (and optionally "
                   "strain_rate and temperature)");
      continue;
    }
    if ((int) f.size() != ncol)
      fail(line, std::to_string(f.size()) + " values, the header has " + std::to_string(ncol));
    std::array<double, 4> r = {0.0, 1.0, 0.0, 0.0};
    for (int k = 0; k < 4; k++) {
      if (col[k] < 0) continue;
      const std::string &v = f[col[k]];
      char *end = nullptr;
      errno = 0;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        fail(line, std::string(column_names[k]) + ": expected a number, got '" + v + "'");
      r[k] = x;
    }
    if (r[0] < 0.0) fail(line, "strain must be >= 0, got " + f[col[0]]);
    if (r[1] <= 0.0) fail(line, "strain_rate must be > 0, got " + f[col[1]]);
    if (r[3] <= 0.0) fail(line, "flow_stress must be > 0, got " + f[col[3]]);
    rows.push_back(r);
    row_line.push_back(line);
  }
  if (ncol == 0) fail(0, "no header line (strain, flow_stress, ...)");
  if (rows.empty()) fail(0, "no data rows");

  FlowTable t;
  for (int a = 0; a < 3; a++) {
    for (const auto &r : rows) t.axis_[a].push_back(r[a]);
    std::sort(t.axis_[a].begin(), t.axis_[a].end());
    t.axis_[a].erase(std::unique(t.axis_[a].begin(), t.axis_[a].end()), t.axis_[a].end());
  }
  const size_t ne = t.axis_[STRAIN].size(), nr = t.axis_[RATE].size(),
               nt = t.axis_[TEMPERATURE].size();
  t.sigma_.assign(ne * nr * nt, -1.0);
  for (size_t k = 0; k < rows.size(); k++) {
    size_t idx[3];
    for (int a = 0; a < 3; a++)
      idx[a] = std::lower_bound(t.axis_[a].begin(), t.axis_[a].end(), rows[k][a]) -
          t.axis_[a].begin();
    double &s = t.sigma_[(idx[2] * nr + idx[1]) * ne + idx[0]];
    if (s > 0.0) fail(row_line[k], "the grid point of this row was given before");
    s = rows[k][3];
  }
  for (size_t it = 0; it < nt; it++)
    for (size_t ir = 0; ir < nr; ir++)
      for (size_t ie = 0; ie < ne; ie++)
        if (t.at(ie, ir, it) < 0.0) {
          std::ostringstream msg;
          msg.precision(10);
          msg << "no row for strain " << t.axis_[STRAIN][ie] << ", strain_rate "
              << t.axis_[RATE][ir] << ", temperature " << t.axis_[TEMPERATURE][it]
              << " (the rows must cover every combination of the axes' values, " << ne
              << " x " << nr << " x " << nt << ")";
          fail(0, msg.str());
        }
  for (double &r : t.axis_[RATE]) r = std::log(r);
  return t;
}

FlowTable FlowTable::read_csv(const std::string &path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open flow stress table '" + path + "': " + std::strerror(errno));
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_csv(ss.str(), path);
}

// interval i and weight w of x on an axis: x ~ (1 - w) ax[i] + w ax[i + 1], clamped to its
// ends; a single-valued axis gives i = 0, w = 0
static void locate(const std::vector<double> &ax, double x, int &i, double &w)
{
  i = 0;
  w = 0.0;
  if (ax.size() < 2 || x <= ax.front()) return;
  if (x >= ax.back()) {
    i = ax.size() - 2;
    w = 1.0;
    return;
  }
  i = std::upper_bound(ax.begin(), ax.end(), x) - ax.begin() - 1;
  w = (x - ax[i]) / (ax[i + 1] - ax[i]);
}

double FlowTable::stress(double eps, double rate, double T) const
{
  int ie, ir, it;
  double we, wr, wt;
  locate(axis_[STRAIN], eps, ie, we);
  locate(axis_[RATE], std::log(std::max(rate, 1.0e-300)), ir, wr);
  locate(axis_[TEMPERATURE], T, it, wt);
  const int de = axis_[STRAIN].size() > 1, dr = axis_[RATE].size() > 1,
            dt = axis_[TEMPERATURE].size() > 1;
  double s = 0.0;
  for (int a = 0; a <= dt; a++)
    for (int b = 0; b <= dr; b++)
      for (int c = 0; c <= de; c++)
        s += (a ? wt : 1.0 - wt) * (b ? wr : 1.0 - wr) * (c ? we : 1.0 - we) *
            at(ie + c, ir + b, it + a);
  return s;
}

double FlowTable::slope(double eps, double rate, double T) const
{
  const std::vector<double> &ax = axis_[STRAIN];
  if (ax.size() < 2 || eps < ax.front() || eps >= ax.back()) return 0.0;
  int ie, ir, it;
  double we, wr, wt;
  locate(ax, eps, ie, we);
  locate(axis_[RATE], std::log(std::max(rate, 1.0e-300)), ir, wr);
  locate(axis_[TEMPERATURE], T, it, wt);
  const int dr = axis_[RATE].size() > 1, dt = axis_[TEMPERATURE].size() > 1;
  double s = 0.0;
  for (int a = 0; a <= dt; a++)
    for (int b = 0; b <= dr; b++)
      s += (a ? wt : 1.0 - wt) * (b ? wr : 1.0 - wr) *
          (at(ie + 1, ir + b, it + a) - at(ie, ir + b, it + a));
  return s / (ax[ie + 1] - ax[ie]);
}

std::vector<double> FlowTable::pack() const
{
  std::vector<double> out;
  for (const auto &ax : axis_) out.push_back(ax.size());
  for (const auto &ax : axis_) out.insert(out.end(), ax.begin(), ax.end());
  out.insert(out.end(), sigma_.begin(), sigma_.end());
  return out;
}

FlowTable FlowTable::unpack(const double *data, std::size_t n)
{
  FlowTable t;
  if (n < 3) throw std::runtime_error("flow stress table in the restart file is damaged");
  size_t sizes[3], total = 3, cells = 1;
  for (int a = 0; a < 3; a++) {
    sizes[a] = (size_t) data[a];
    total += sizes[a];
    cells *= sizes[a];
  }
  if (n != total + cells || cells == 0)
    throw std::runtime_error("flow stress table in the restart file is damaged");
  const double *p = data + 3;
  for (int a = 0; a < 3; a++) {
    t.axis_[a].assign(p, p + sizes[a]);
    p += sizes[a];
  }
  t.sigma_.assign(p, p + cells);
  return t;
}

}    // namespace TLSPH
