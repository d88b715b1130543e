#pragma once
// Helpers shared by the test files.
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "twip/errors.hpp"

namespace twip::testing {

/// A file of the source tree, e.g. "models/paper.yaml".
inline std::string source_file(const std::string& relative) {
  return std::string(TWIP_SOURCE_DIR) + "/" + relative;
}

/// Runs `action`, expects InputError whose message holds every fragment, and prints the
/// message so a test log doubles as a catalogue of what users see.
inline void expect_input_error(const std::function<void()>& action,
                               const std::vector<std::string>& fragments) {
  try {
    action();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string message = e.what();
    std::cout << "[  message ] " << message << "\n";
    for (const std::string& fragment : fragments)
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message lacks \"" << fragment << "\": " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
  }
}

}  // namespace twip::testing
