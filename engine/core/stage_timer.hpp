// Wall-clock seconds per named pipeline stage, in the order the stages ran.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace nlos {

struct StageTimes {
  std::vector<std::pair<std::string, double>> entries;
  void add(const std::string& name, double seconds) { entries.emplace_back(name, seconds); }
  double total() const {
    double t = 0;
    for (const auto& e : entries) t += e.second;
    return t;
  }
};

// Measures from construction to stop() (or destruction) and records into `times` if given.
class ScopedStage {
 public:
  ScopedStage(StageTimes* times, std::string name)
      : times_(times), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStage() { stop(); }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;
  double stop() {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (times_ && !stopped_) times_->add(name_, s);
    stopped_ = true;
    return s;
  }

 private:
  StageTimes* times_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
  bool stopped_ = false;
};

}  // namespace nlos
