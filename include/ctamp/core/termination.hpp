#pragma once
/// One termination object bounds every planner call in ctamp (task search,
/// motion queries, the TAMP engine), so an executor can pre-empt all of them
/// with a single flag, as OMPL's PlannerTerminationCondition does.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>

namespace ctamp {

/// Wall-clock deadline, an expansion/iteration budget and an external stop flag.
/// Cheap to copy; copies share the stop flag.
class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// No limit at all (still cancellable through request_stop()).
  Termination() : stop_(std::make_shared<std::atomic<bool>>(false)) {}

  /// Stops after `seconds` of wall-clock time from now (<= 0 or inf: no time limit).
  static Termination after_seconds(double seconds) {
    Termination t;
    t.set_time_limit(seconds);
    return t;
  }

  void set_time_limit(double seconds) {
    if (seconds > 0 && seconds < 1e9) {
      deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
      has_deadline_ = true;
    } else {
      has_deadline_ = false;
    }
  }
  /// Maximum number of expansions (task search) or iterations; 0 = unlimited.
  void set_max_expansions(std::uint64_t n) { max_expansions_ = n; }
  std::uint64_t max_expansions() const { return max_expansions_; }

  /// Asks every holder of this object (or of a copy) to stop as soon as it can.
  void request_stop() const { stop_->store(true, std::memory_order_relaxed); }
  bool stop_requested() const { return stop_->load(std::memory_order_relaxed); }

  /// True when the time limit passed or a stop was requested.
  bool should_stop() const {
    if (stop_requested()) return true;
    return has_deadline_ && Clock::now() >= deadline_;
  }
  /// Same, plus the expansion budget.
  bool should_stop(std::uint64_t expansions) const {
    if (max_expansions_ != 0 && expansions >= max_expansions_) return true;
    return should_stop();
  }
  /// Seconds left until the deadline (infinity when there is none), never negative.
  double seconds_left() const {
    if (!has_deadline_) return std::numeric_limits<double>::infinity();
    const double s = std::chrono::duration<double>(deadline_ - Clock::now()).count();
    return s > 0 ? s : 0.0;
  }
  /// A termination with the same stop flag and expansion budget, whose
  /// deadline is the earlier of this one's and `seconds` from now.
  Termination sub(double seconds) const {
    Termination t = *this;
    const auto d = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    if (seconds > 0 && seconds < 1e9 && (!has_deadline_ || d < deadline_)) {
      t.deadline_ = d;
      t.has_deadline_ = true;
    }
    return t;
  }

 private:
  std::shared_ptr<std::atomic<bool>> stop_;
  Clock::time_point deadline_{};
  bool has_deadline_ = false;
  std::uint64_t max_expansions_ = 0;
};

}  // namespace ctamp
