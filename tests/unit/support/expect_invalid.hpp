#pragma once
// Asserts that a call is refused with std::invalid_argument whose message names the problem.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace msk::test_data {

/// Runs f and expects it to throw std::invalid_argument mentioning `needle` (any message when
/// empty); a call that returns is a failure.
template <typename F>
void expect_invalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "accepted; expected an error mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace msk::test_data
