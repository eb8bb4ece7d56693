#include "fg/common/main_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace {

int returns_seven(int, char**) { return 7; }
int throws_runtime_error(int, char**) { throw std::runtime_error("no such scene 'x.xml'"); }
int throws_an_int(int, char**) { throw 42; }
int counts_its_arguments(int argc, char**) { return argc; }

}  // namespace

TEST(MainGuard, PassesTheArgumentsAndReturnsTheFunctionsOwnCode) {
  char a0[] = "tool", a1[] = "--flag";
  char* argv[] = {a0, a1, nullptr};
  EXPECT_EQ(fg::guarded_main("tool", returns_seven, 2, argv), 7);
  EXPECT_EQ(fg::guarded_main("tool", counts_its_arguments, 2, argv), 2);
}

TEST(MainGuard, AnEscapingExceptionIsOneFatalLineAndTheToolsCode) {
  char a0[] = "tool";
  char* argv[] = {a0, nullptr};
  testing::internal::CaptureStderr();
  const int code = fg::guarded_main("tool", throws_runtime_error, 1, argv, 3);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 3);
  EXPECT_NE(err.find("ERROR: fatal: no such scene 'x.xml'"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

TEST(MainGuard, AnExceptionOfAnyTypeIsCaught) {
  char a0[] = "tool";
  char* argv[] = {a0, nullptr};
  testing::internal::CaptureStderr();
  EXPECT_EQ(fg::guarded_main("tool", throws_an_int, 1, argv), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("fatal: an exception that is not a std::exception"),
            std::string::npos);
}
