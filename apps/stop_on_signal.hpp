#pragma once
// SIGINT and SIGTERM stop the tools' planner calls cleanly: the handler sets
// the stop flag of a Termination. The guard must live within the
// Termination's lifetime (declare it after the options that own it): when it
// goes, the signals are ignored (the work is done, the output being written)
// and the handler stops touching the flag about to be destroyed. A signal
// during exit otherwise wrote through a dangling pointer (ASan found it: a
// SIGINT as ctamp-plan returned from main deadlocked the leak checker).
#include <atomic>
#include <csignal>

#include "ctamp/core/termination.hpp"

namespace ctamp::apps {

class StopOnSignal {
 public:
  explicit StopOnSignal(const Termination& t) {
    target().store(&t);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
  ~StopOnSignal() {
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    target().store(nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  static std::atomic<const Termination*>& target() {
    static std::atomic<const Termination*> t{nullptr};
    return t;
  }
  static void on_signal(int) {
    if (const Termination* t = target().load()) t->request_stop();
  }
};

}  // namespace ctamp::apps
