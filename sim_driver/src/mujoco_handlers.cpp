#include "fg/sim/mujoco_handlers.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <mujoco/mujoco.h>

namespace fg::sim {

namespace {

std::atomic<int64_t> g_warnings{0};

void on_error(const char* msg) {
  std::fprintf(stderr, "[sim] FATAL MuJoCo error: %s\n", msg);
  std::fflush(stderr);
  std::fflush(stdout);
  // MuJoCo's error callback must not return; _Exit skips static destructors that could touch a
  // half-built model (stdout/stderr are flushed above).
  std::_Exit(kMujocoErrorExitCode);
}

void on_warning(const char* msg) {
  const int64_t n = ++g_warnings;
  if (n <= 20 || n % 1000 == 0) {
    std::fprintf(stderr, "[sim] MuJoCo warning #%lld: %s\n", static_cast<long long>(n), msg);
  }
}

}  // namespace

void install_headless_mujoco_handlers() {
  mju_user_error = on_error;
  mju_user_warning = on_warning;
}

int64_t mujoco_warning_count() { return g_warnings.load(); }

bool check_mujoco_version() {
  if (mj_version() != mjVERSION_HEADER) {
    std::fprintf(stderr, "[sim] MuJoCo library version %d differs from header version %d\n", mj_version(),
                 mjVERSION_HEADER);
    return false;
  }
  return true;
}

}  // namespace fg::sim
