#pragma once
// modyn simulate --plot DIR: the run's joint positions, velocities and energy
// over time, as SVG and PNG figures (include/modyn/io/plot.hpp).
#include <string>
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn::cli {

// Samples of a run, thinned to at most `capacity` (every stride-th step kept,
// the stride doubling when the record is full), so that a 10^8-step run plots
// as fast as a short one and the record's memory is bounded.
class SimulationRecord {
 public:
  SimulationRecord(const Model& model, std::size_t capacity = 2000);
  // Whether offer() at this step would keep the sample (to skip computing
  // what it would be given).
  bool keeps(long step) const { return step % stride_ == 0; }
  // Offer the state after step `step` (0: the initial state); kept when the
  // step is a multiple of the current stride, or when it is the run's last.
  void offer(long step, double t, const VectorX& q, const VectorX& v, double kinetic,
             double potential, bool last = false);
  std::size_t size() const { return t_.size(); }

  // Writes DIR/joint_positions, DIR/joint_velocities and DIR/energy, each as
  // .svg and (when modyn has PNG) .png; returns the paths written.
  std::vector<std::string> write(const std::string& dir, const std::string& title) const;

 private:
  void thin();
  const Model& model_;
  std::size_t capacity_;
  long stride_ = 1;
  std::vector<double> t_, kinetic_, potential_;
  std::vector<std::vector<double>> q_, v_;  // per coordinate
};

}  // namespace modyn::cli
