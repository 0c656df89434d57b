#pragma once
// Expected errors: robot.init() (expectInitError) or any statement
// (EXPECT_ERROR) must throw the given exception with a message containing `part`.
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

// `statement` must throw exception_type with a message containing `part`.
#define EXPECT_ERROR(statement, exception_type, part)                                              \
  do {                                                                                             \
    try {                                                                                          \
      (void)(statement);                                                                           \
      ADD_FAILURE() << "no exception from: " #statement;                                           \
    } catch (const exception_type& e_) {                                                           \
      EXPECT_NE(std::string(e_.what()).find(part), std::string::npos) << "message: " << e_.what(); \
    }                                                                                              \
  } while (false)
