// The viewer page in a build without node and npm (CMakeLists.txt compiles this
// instead of the generated bundle): writing a page fails with a clear message.
#include "modyn/errors.hpp"
#include "viewer_bundle.hpp"

namespace modyn::viewer_bundle {

namespace {
[[noreturn]] void unavailable() {
  throw Error(
      "the web viewer is not in this build of modyn: it was configured without node and npm "
      "(scripts/setup.sh installs them and runs npm ci in viewer/)");
}
}  // namespace

bool available() {
  return false;
}
std::string pageBefore() {
  unavailable();
}
std::string pageAfter() {
  unavailable();
}

}  // namespace modyn::viewer_bundle
