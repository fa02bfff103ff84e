#pragma once

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace tactex::sim {

/// What ODE's dError / dDebug (its assertions) become: thrown from the
/// handler, out of the ODE call that failed.
class OdeFatalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reference-counted guard around ODE's process-wide initialisation
/// (dInitODE2 / dCloseODE) and its error, debug and message handlers.
/// Every SimWorld holds one, so several worlds live in one process and ODE is
/// closed when the last one goes.
///
/// Error handling: dMessage (non-fatal solver warnings) is recorded in a
/// thread_local log that the stepping code drains after each physics step
/// (OdeContext::TakeMessages) and returns to ODE. dError / dDebug are ODE's
/// assertions, after which ODE itself would exit() or abort(): their handler
/// throws OdeFatalError instead, which unwinds out of the failing ODE call
/// (ODE is C++ with unwind tables). SimWorld::Advance turns it into a
/// Status::Fault naming the assertion and refuses further steps; the world is
/// never stepped again (a new Configure builds a new one), since ODE's state
/// after an interrupted call is not trusted. They are not expected at run
/// time: every command is validated (finite, in range) before it reaches ODE,
/// and every body's state is checked before and after each substep, so a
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
  /// Debian's ODE 0.16.2 is built without OU/TLS: dRand's seed (quickstep's
  /// constraint reordering) and the trimesh colliders' cache are process
  /// globals. Worlds stepped on several threads of one process hold
  /// StepMutex around seed-set / step / seed-read and TrimeshMutex around
  /// every dCollide that may involve an ODE trimesh (docs/ARCHITECTURE.md).
  static std::mutex& StepMutex();
  static std::mutex& TrimeshMutex();
};

}  // namespace tactex::sim
