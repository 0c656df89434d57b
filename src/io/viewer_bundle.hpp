#pragma once
// Internal to modyn (not installed): the viewer page around its data, made at
// build time by viewer/build.mjs (three.js, OrbitControls and viewer/src
// bundled into the HTML of viewer/page.html), or viewer_bundle_unavailable.cpp
// in a build without node and npm.
#include <string>

namespace modyn::viewer_bundle {

bool available();
// The page up to the data's place, and after it; the data is JSON with no "</".
std::string pageBefore();
std::string pageAfter();

}  // namespace modyn::viewer_bundle
