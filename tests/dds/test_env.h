#pragma once
// Isolation of DDS tests: a domain id per test executable (set by CTest through
// COILSIM_TEST_DOMAIN) and a session (partition) per test and process.
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace coilsim::test {

inline int TestDomain(int fallback) {
  const char* text = std::getenv("COILSIM_TEST_DOMAIN");
  if (text == nullptr || text[0] == '\0') return fallback;
  return std::atoi(text);
}

inline std::string TestSession(const std::string& test_name) {
  return test_name + "-" + std::to_string(getpid());
}

}  // namespace coilsim::test
