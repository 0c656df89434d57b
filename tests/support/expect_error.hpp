#pragma once
// Expected errors: robot.init() (expectInitError) or any statement
// (EXPECT_ERROR) must throw the given exception with a message containing `part`;
// expectErrorContaining checks several parts of one message.
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

// f() must throw E with a message containing every one of `parts`.
template <class E, class F>
void expectErrorContaining(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning " << parts.front();
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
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
