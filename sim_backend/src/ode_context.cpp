#include "ode_context.hpp"

#include <cstdarg>
#include <cstdio>
#include <mutex>

#include <ode/ode.h>

namespace tactex::sim {
namespace {

std::mutex g_mutex;   // guards g_refcount and the ODE init/close calls
int g_refcount = 0;   // ODE's own init guard: the one allowed global
thread_local std::vector<std::string> t_messages;

std::string Format(const char* kind, int num, const char* msg, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof(buf), msg, ap);
  return std::string(kind) + " " + std::to_string(num) + ": " + buf;
}

extern "C" void OnOdeMessage(int num, const char* msg, va_list ap) {
  // non-fatal: record, ODE continues; never throws
  if (t_messages.size() < 64) t_messages.push_back(Format("ODE message", num, msg, ap));
}

extern "C" void OnOdeFatal(int num, const char* msg, va_list ap) {
  // ODE would exit()/abort() if this returned. ODE is C++ built with unwind
  // tables, so the exception travels out through its frames to the caller's
  // catch (SimWorld::Advance, the backend's Configure); that world is then
  // faulted for good and never stepped again.
  throw OdeFatalError(Format("ODE assertion", num, msg, ap));
}

}  // namespace

OdeContext::OdeContext() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_refcount++ == 0) {
    dInitODE2(0);
    dSetMessageHandler(&OnOdeMessage);
    dSetErrorHandler(&OnOdeFatal);
    dSetDebugHandler(&OnOdeFatal);
  }
  dAllocateODEDataForThread(dAllocateMaskAll);
}

OdeContext::~OdeContext() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_refcount == 0) dCloseODE();
}

void OdeContext::PrepareThread() { dAllocateODEDataForThread(dAllocateMaskAll); }

std::vector<std::string> OdeContext::TakeMessages() {
  std::vector<std::string> out;
  out.swap(t_messages);
  return out;
}

std::mutex& OdeContext::StepMutex() {
  static std::mutex m;
  return m;
}

std::mutex& OdeContext::TrimeshMutex() {
  static std::mutex m;
  return m;
}

int OdeContext::RefCount() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_refcount;
}

}  // namespace tactex::sim
