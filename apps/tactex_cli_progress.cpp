#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "tactex_cli.hpp"

namespace tactex::cli {

using namespace std::chrono_literals;

ProgressBar::ProgressBar(int steps, bool enabled) : steps_(steps), enabled_(enabled && isatty(2)) {}

void ProgressBar::Update(const exploration::ProgressSample& p) {
  std::lock_guard<std::mutex> lock(m_);
  last_ = p;
  Draw(false);
}

void ProgressBar::Event(const exploration::ReconfigurationEvent& e) {
  std::lock_guard<std::mutex> lock(m_);
  if (e.kind == exploration::ReconfigurationEvent::Kind::kSmallStart) ++small_;
  if (e.kind == exploration::ReconfigurationEvent::Kind::kLargeStart) ++large_;
}

void ProgressBar::Done() {
  std::lock_guard<std::mutex> lock(m_);
  Draw(true);
  if (enabled_) std::fputc('\n', stderr);
}

// one line that fits the terminal (TIOCGWINSZ; 80 columns when unknown),
// redrawn in place and cleared to its end: the most useful fields first,
// the rest dropped when the terminal is narrow
void ProgressBar::Draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - drawn_ < 100ms) return;
  drawn_ = now;
  if (!enabled_) return;
  if (!started_) {
    started_ = true;
    t0_ = now;
    step0_ = last_.step;
  }
  winsize ws{};
  const int cols = ioctl(2, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20 ? ws.ws_col : 80;
  const double f = steps_ > 0 ? std::min(1.0, double(last_.step) / steps_) : 0.0;
  const double secs = std::chrono::duration<double>(now - t0_).count();
  const double rate = secs > 0.2 ? (last_.step - step0_) / secs : 0.0;  // control periods per second
  char eta[32] = "";
  if (rate > 0.0 && last_.step < steps_) {
    const int left = static_cast<int>((steps_ - last_.step) / rate + 0.5);
    std::snprintf(eta, sizeof eta, " ETA %d:%02d", left / 60, left % 60);
  }
  char fields[4][96];
  std::snprintf(fields[0], sizeof fields[0], " %d/%d", last_.step, steps_);
  std::snprintf(fields[1], sizeof fields[1], " %d contacts", last_.contacts);
  std::snprintf(fields[2], sizeof fields[2], " %.0f steps/s%s", rate, eta);
  std::snprintf(fields[3], sizeof fields[3], " P_a %d/%d  reconf %d+%d  %s", last_.attractive_remaining,
                last_.attractive_initial, small_, large_, exploration::ControlStateName(last_.state));
  const int bar_w = std::clamp(cols / 5, 10, 30);
  std::string text;
  for (const auto* field : fields)
    if (static_cast<int>(text.size() + std::strlen(field)) + bar_w + 3 < cols) text += field;
  const int n = static_cast<int>(f * bar_w);
  const std::string line = "\r[" + std::string(n, '#') + std::string(bar_w - n, '.') + "]" + text + "\x1b[K";
  std::fputs(line.c_str(), stderr);
}

}  // namespace tactex::cli
