// Every process's main(): runs its do_main so that an exception nothing below it caught ends the process
// with one clear line on stderr and the tool's exit code for "could not run", instead of std::terminate's
// abort (no message but "terminate called", SIGABRT, and a core file).
#pragma once

namespace fg {

using MainFunction = int (*)(int argc, char** argv);

// Returns fn's own exit code, or fatal_code after logging "fatal: <what>" under the process's name
// (fg::log::process_name(), set to `name` if the process had not named itself yet).
int guarded_main(const char* name, MainFunction fn, int argc, char** argv, int fatal_code = 1) noexcept;

}  // namespace fg
