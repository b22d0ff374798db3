#pragma once

namespace odamot::transport {

// Process-wide SIGINT/SIGTERM handling through a self-pipe, so that a node's
// poll() on the LCM file descriptor also wakes up for a signal and handle()
// never blocks a shutdown.

// Installs the handlers once per process (later calls do nothing). Throws
// std::system_error if the pipe or the handlers cannot be set up.
void installShutdownHandlers();
// Readable once a shutdown was requested; -1 before installShutdownHandlers().
int shutdownFd();
// A signal arrived (or requestShutdown() was called).
bool shutdownRequested();
// The signal that requested the shutdown (0: none, or requestShutdown()).
int shutdownSignal();
// Requests a shutdown as a signal would (async-signal-safe).
void requestShutdown();

}  // namespace odamot::transport
