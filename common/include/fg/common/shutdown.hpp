// Cooperative shutdown: SIGINT/SIGTERM set a flag that every loop polls, so a process stops at a tick
// boundary, flushes its logs and writes its results instead of dying mid-write.
#pragma once

namespace fg {

void install_shutdown_handlers();
bool shutdown_requested();
void request_shutdown();
// The signal that asked for shutdown (0 if none or if requested from code).
int shutdown_signal();

}  // namespace fg
