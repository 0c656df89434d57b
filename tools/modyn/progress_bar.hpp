#pragma once
// A progress bar on stderr for the commands' long work: drawn only when stderr
// is a terminal and the work has run for more than a second, erased at the end.
#include <chrono>
#include <cstddef>
#include <string>

namespace modyn::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string what);
  ~ProgressBar();  // erases the bar
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  void update(std::size_t done, std::size_t total);

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  bool terminal_ = false;
  bool drawn_ = false;
};

}  // namespace modyn::cli
