#pragma once
// The subcommands of the `modyn` tool. Each writes its result to `out` only
// when it succeeds and throws (modyn::Error, cli::InputError) otherwise.
#include <ostream>
#include <string>

#include "cli_common.hpp"

namespace modyn::cli {

struct InfoOptions {
  ModelOptions model;
  bool json = false;
};
void runInfo(const InfoOptions& options, std::ostream& out);

struct ComputeOptions {
  ModelOptions model;
  std::string frame;
  std::string states_path;
  int indent = -1;  // -1: compact JSON on one line
};
void runCompute(const ComputeOptions& options, std::ostream& out);

}  // namespace modyn::cli
