#pragma once

#include <string>
#include <vector>

namespace tactex::sim {

/// Reference-counted guard around ODE's process-wide initialisation
/// (dInitODE2 / dCloseODE) and its error, debug and message handlers.
/// Every SimWorld holds one, so several worlds live in one process and ODE is
/// closed when the last one goes.
///
/// Error handling: ODE's handlers are C callbacks that must not throw (and we
/// do not longjmp). They record the message in a thread_local log that the
/// stepping code drains after each physics step (OdeContext::TakeMessages).
/// dMessage (non-fatal solver warnings) returns to ODE and is reported after
/// the step. dError / dDebug are ODE's assertions: ODE itself calls
/// exit()/abort() after the handler returns, so the handler can only print
/// the recorded message to stderr first. We never trigger them at run time:
/// every command is validated (finite, in range) before it reaches ODE, and
/// every body's state is checked before and after each substep, so a
/// diverging body is reported as Status::Fault before ODE sees a NaN.
class OdeContext {
 public:
  OdeContext();
  ~OdeContext();
  OdeContext(const OdeContext&) = delete;
  OdeContext& operator=(const OdeContext&) = delete;

  /// Makes sure ODE's per-thread data (collision caches) exists for the
  /// calling thread; call before using a world from a new thread.
  static void PrepareThread();
  /// Messages ODE reported on this thread since the last call, then clears.
  static std::vector<std::string> TakeMessages();
  /// Number of live guards (for tests).
  static int RefCount();
};

}  // namespace tactex::sim
