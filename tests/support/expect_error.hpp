#pragma once
// robot.init() must throw E with a message containing `part`.
#include <gtest/gtest.h>

#include <string>

#include "modyn/modyn.hpp"

namespace modyn::test {

template <class E = ModelError>
void expectInitError(Manipulator& robot, const std::string& part) {
  try {
    robot.init();
    ADD_FAILURE() << "init() accepted the model; expected an error containing: " << part;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace modyn::test
