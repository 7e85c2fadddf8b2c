#pragma once
// Runs f, expects it to throw E, and returns the message (empty if it did not throw).
#include <gtest/gtest.h>

#include <string>

namespace grancal::testing {

template <typename E, typename F>
std::string thrown_message(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw the wrong type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

inline bool mentions(const std::string& message, const std::string& word) { return message.find(word) != std::string::npos; }

}  // namespace grancal::testing
