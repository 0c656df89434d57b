#pragma once
// Load any supported model file by its extension: .urdf, .yaml / .yml.
#include <memory>
#include <string>

#include "modyn/manipulator.hpp"

namespace modyn {

struct LoadOptions {
  bool strict_inertia = false;  // see UrdfOptions::strict_inertia
  bool floating_base = false;   // URDF only
};

std::unique_ptr<Manipulator> loadModel(const std::string& path, const LoadOptions& options = {});

}  // namespace modyn
