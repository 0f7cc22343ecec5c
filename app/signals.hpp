// SIGINT and SIGTERM during a run. The first signal sets a flag (an async-signal-safe handler:
// one store to a lock-free atomic); the run polls it between steps, finishes the step, flushes
// its streamed files, writes its final snapshot and summary.json (status "interrupted") and
// exits with 128 + the signal (130 for INT, 143 for TERM). A second signal exits at once
// (_exit): every file on disk is then still consistent, for snapshots, .pvd collections and
// summary.json are written through a temporary file and a rename, and the CSV streams append
// whole lines with one write(2) each (io/csv_stream.hpp).
#pragma once

namespace fictio::app {

// Installs the handlers (idempotent). Call once before a run starts.
void install_stop_handlers();
// The signal that asked the run to stop (SIGINT or SIGTERM), 0 while none did.
int stop_signal();
// "SIGINT" / "SIGTERM" ("" while none).
const char* stop_signal_name();
// The exit status of a run stopped by stop_signal(): 128 + its number.
int stop_exit_status();

}  // namespace fictio::app
