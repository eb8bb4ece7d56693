#include "fg/common/main_guard.hpp"

#include <cstdio>
#include <exception>

#include "fg/common/log.hpp"

namespace fg {

int guarded_main(const char* name, MainFunction fn, int argc, char** argv, int fatal_code) noexcept {
  try {
    if (log::process_name() == "fg") log::set_process_name(name);
    return fn(argc, argv);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("fatal: %s", e.what());
  } catch (...) {
    FG_LOG_ERROR("fatal: an exception that is not a std::exception");
  }
  return fatal_code;
}

}  // namespace fg
