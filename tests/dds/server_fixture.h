#pragma once
// A test fixture with a live coilsim-server child process of its own: the
// test's own session on the executable's loopback domain, stopped with
// SIGTERM (and reaped) at the end of the test. Needs COILSIM_SERVER_PATH and
// COILSIM_CASES_DIR defined by the test's CMake target.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "child_process.h"
#include "test_env.h"

namespace coilsim::test {

class ServerPerTest : public ::testing::Test {
 protected:
  explicit ServerPerTest(int default_domain) : default_domain_(default_domain) {}

  void SetUp() override {
    session_ = TestSession(::testing::UnitTest::GetInstance()->current_test_info()->name());
    domain_ = std::to_string(TestDomain(default_domain_));
  }
  // Starts the server on server/cases/CASE_NAME.json, without a session log.
  void StartServer(const std::string& case_name = "free-helical") {
    server_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{COILSIM_SERVER_PATH, "--case", std::string(COILSIM_CASES_DIR) + "/" + case_name + ".json",
                                 "--domain", domain_, "--session", session_, "--no-session-log"},
        "", ScratchPath(session_ + ".server.err"));
    ASSERT_TRUE(server_->started()) << server_->error();
  }
  void TearDown() override {
    if (server_) {
      server_->Signal(SIGTERM);
      server_->WaitExit(std::chrono::milliseconds(5000));
    }
  }

  const int default_domain_;
  std::string session_, domain_;
  std::unique_ptr<ChildProcess> server_;
};

}  // namespace coilsim::test
