#include "deconv/temporal_gating.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "preprocess/echo_window.hpp"

namespace nlos {
namespace {

constexpr int kMarginBins = 8;          // bins kept beyond the IRF's rise and tail
constexpr int kMinBackgroundBins = 16;  // fewer bins than this measure no background

std::vector<TemporalWindow> checked_given_windows(std::vector<TemporalWindow> ws, int nt) {
  std::sort(ws.begin(), ws.end(), [](auto& a, auto& b) { return a.start < b.start; });
  for (std::size_t k = 0; k < ws.size(); ++k) {
    const TemporalWindow& w = ws[k];
    std::ostringstream msg;
    msg << "--window " << w.start << ":" << w.length;
    if (w.start + w.length > nt) {
      msg << " ends past the " << nt << " time bins of the (binned) cube";
      throw InputError(msg.str());
    }
    if (k > 0 && ws[k - 1].start + ws[k - 1].length > w.start) {
      msg << " overlaps --window " << ws[k - 1].start << ":" << ws[k - 1].length;
      throw InputError(msg.str());
    }
  }
  return ws;
}

// The window for echoes in bins [begin, end): room for the IRF's rise before, its tail after.
TemporalWindow window_around(int begin, int end, int min_length, int first_valid_bin, int nt, const PreparedIrf& irf) {
  TemporalWindow w;
  w.start = std::max(first_valid_bin, begin - irf.origin - kMarginBins);
  const int tail = irf.length() - irf.origin;
  w.length = std::max(min_length, end - w.start + tail + kMarginBins);
  if (w.start + w.length > nt) {
    w.start = std::max(first_valid_bin, nt - w.length);
    w.length = nt - w.start;
  }
  return w;
}

}  // namespace

TemporalWindow parse_window(const std::string& text) {
  const auto colon = text.find(':');
  TemporalWindow w;
  try {
    std::size_t a = 0, b = 0;
    if (colon == std::string::npos) throw 0;
    w.start = std::stoi(text.substr(0, colon), &a);
    w.length = std::stoi(text.substr(colon + 1), &b);
    if (a != colon || b != text.size() - colon - 1) throw 0;
  } catch (...) {
    throw InputError("--window expects START:LEN in bins, got '" + text + "'");
  }
  if (w.start < 0 || w.length < 1) throw InputError("--window " + text + ": START must be >= 0 and LEN >= 1");
  return w;
}

std::vector<TemporalWindow> parse_windows(const std::string& list) {
  std::vector<TemporalWindow> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = list.find(',', from);
    out.push_back(parse_window(list.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

std::vector<TemporalWindow> choose_windows(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                                           const std::vector<TemporalWindow>& given, int default_window_bins,
                                           std::string* chosen_by) {
  const int nt = cube.nt;
  if (!given.empty()) {
    if (chosen_by) *chosen_by = "--window";
    return checked_given_windows(given, nt);
  }
  const std::vector<double> profile = cube.temporal_profile();
  const EchoWindow echo = find_echo_window(profile, first_valid_bin);
  if (!echo.found) {
    if (chosen_by) *chosen_by = "no echo found: all bins after the direct return";
    return {TemporalWindow{first_valid_bin, nt - first_valid_bin}};
  }
  if (chosen_by) *chosen_by = "echo window";
  // A quiet gap is worth a split when the two windows around it, with their IRF margins,
  // would still leave bins between them.
  const int min_gap = 2 * (irf.length() + kMarginBins);
  const int smooth = std::max(4, static_cast<int>(std::lround(irf.fwhm_bins)));
  const std::vector<BinRange> groups = find_echo_groups(profile, first_valid_bin, echo, smooth, min_gap);
  const TemporalWindow single =
      window_around(groups.front().begin, groups.back().end, default_window_bins, first_valid_bin, nt, irf);
  if (groups.size() == 1 || single.length <= default_window_bins) return {single};
  std::vector<TemporalWindow> ws;
  for (const BinRange& g : groups) {
    TemporalWindow w = window_around(g.begin, g.end, 0, first_valid_bin, nt, irf);
    if (!ws.empty() && ws.back().start + ws.back().length >= w.start) {
      const int end = std::max(ws.back().start + ws.back().length, w.start + w.length);
      ws.back().length = end - ws.back().start;
    } else {
      ws.push_back(w);
    }
  }
  if (ws.size() <= 1) return {single};
  if (chosen_by) *chosen_by = "echo groups";
  return ws;
}

BackgroundBins background_bins(const std::vector<TemporalWindow>& windows, int first_valid_bin, int nt) {
  BackgroundBins b;
  if (windows.empty()) return b;
  const int span_begin = windows.front().start, span_end = windows.back().start + windows.back().length;
  b.begin = first_valid_bin;
  b.end = span_begin;
  if (b.end - b.begin < kMinBackgroundBins) {
    b.begin = span_end;
    b.end = nt;
  }
  b.valid = b.end - b.begin >= kMinBackgroundBins;
  return b;
}

}  // namespace nlos
