#include "io/irf_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "io/file_probe.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"
#include "metrics/signal_stats.hpp"

namespace nlos {
namespace {

void check_irf(Irf& irf) {
  const std::string& p = irf.source;
  if (irf.counts.size() < 2) throw InputError(p + ": IRF needs at least 2 samples");
  if (irf.has_times() && irf.time_s.size() != irf.counts.size())
    throw InputError(p + ": IRF times and counts differ in length");
  bool positive = false;
  for (std::size_t i = 0; i < irf.counts.size(); ++i) {
    if (!std::isfinite(irf.counts[i])) throw InputError(p + ": IRF holds NaN or Inf at sample " + std::to_string(i));
    positive = positive || irf.counts[i] > 0;
    if (irf.has_times()) {
      if (!std::isfinite(irf.time_s[i])) throw InputError(p + ": IRF time is NaN or Inf at sample " + std::to_string(i));
      if (i > 0 && !(irf.time_s[i] > irf.time_s[i - 1]))
        throw InputError(p + ": IRF times must increase (sample " + std::to_string(i) + ")");
    }
  }
  if (!positive) throw InputError(p + ": IRF holds no positive counts");
}

Irf read_mat_irf(const std::string& path) {
  MatFile mat(path);
  Irf irf;
  irf.source = path;
  auto vec = [&](const char* name) { return mat.read(name).values; };
  if (mat.has("t_1") && mat.has("counts_1")) {
    irf.time_s = vec("t_1");
    irf.counts = vec("counts_1");
  } else if (mat.has("t") && mat.has("counts")) {
    irf.time_s = vec("t");
    irf.counts = vec("counts");
  } else if (mat.has("irf")) {
    irf.counts = vec("irf");
  } else {
    throw InputError(path + ": no IRF variables ('t_1' and 'counts_1', 't' and 'counts', or 'irf')");
  }
  return irf;
}

Irf read_csv_irf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open for reading");
  Irf irf;
  irf.source = path;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::replace(line.begin(), line.end(), ';', ' ');
    std::replace(line.begin(), line.end(), '\t', ' ');
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    std::istringstream fields(line);
    double t, c;
    if (!(fields >> t >> c)) {
      if (irf.counts.empty() && line_no == 1) continue;  // header line
      throw InputError(path + ":" + std::to_string(line_no) + ": expected two numbers (time in seconds, counts)");
    }
    irf.time_s.push_back(t);
    irf.counts.push_back(c);
  }
  return irf;
}

Irf read_npy_irf(const std::string& path) {
  NpyArray a = read_npy(path);
  std::size_t non_singleton = 0;
  for (auto d : a.shape) non_singleton += d != 1;
  if (non_singleton > 1) throw InputError(path + ": an IRF .npy must be a 1-D vector of counts");
  Irf irf;
  irf.source = path;
  irf.counts = std::move(a.values);
  return irf;
}

}  // namespace

std::size_t Irf::peak_index() const { return argmax(counts.data(), counts.size()); }

double Irf::fwhm_samples() const { return nlos::fwhm_samples(counts.data(), counts.size()); }

Irf read_irf(const std::string& path) {
  Irf irf;
  switch (probe_file(path)) {
    case FileKind::Mat5:
    case FileKind::Mat73: irf = read_mat_irf(path); break;
    case FileKind::Npy: irf = read_npy_irf(path); break;
    case FileKind::Text: irf = read_csv_irf(path); break;
    default: throw InputError(path + ": unknown IRF format (expected .mat, two-column CSV or .npy)");
  }
  check_irf(irf);
  return irf;
}

}  // namespace nlos
