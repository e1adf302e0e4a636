#pragma once
/// @file
/// When a run must stop early: a cancellation token (std::stop_token) and an optional wall-clock deadline,
/// asked by every step of the pipeline and every worker thread (docs/design.md, "Threads, cancellation and
/// deadlines").
///
/// Example:
/// @code
/// std::stop_source cancel;                          // cancel.request_stop() from any thread, e.g. a UI button
/// laserseq::StopCondition stop(cancel.get_token());
/// stop = stop.with_timeout(2.0);                    // and at most 2 s of wall time from now
/// if (stop.check() != laserseq::Interruption::kNone) return;
/// @endcode

#include <chrono>
#include <limits>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <utility>

namespace laserseq {

/// Why a run stopped early.
enum class Interruption {
  kNone,       ///< it did not
  kCancelled,  ///< the cancellation token was triggered
  kDeadline,   ///< the wall-clock deadline passed
};

/// Name of an interruption ("none", "cancelled", "deadline").
[[nodiscard]] inline const char* to_string(Interruption i) noexcept {
  switch (i) {
    case Interruption::kNone:
      return "none";
    case Interruption::kCancelled:
      return "cancelled";
    case Interruption::kDeadline:
      return "deadline";
  }
  return "unknown";
}

/// A cancellation token and an optional deadline on the steady clock. A plain value type, cheap to copy;
/// `check` may be called from any number of threads at once (it reads the token's shared state and the
/// clock). The default condition never stops.
class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;  ///< the clock of deadlines

  /// Never stops.
  StopCondition() = default;
  /// Stops when `token` is triggered or, when given, at `deadline`.
  explicit StopCondition(std::stop_token token, std::optional<Clock::time_point> deadline = std::nullopt)
      : token_(std::move(token)), deadline_(deadline) {}

  /// The same token with the earlier of this deadline and `deadline`.
  [[nodiscard]] StopCondition with_deadline(Clock::time_point deadline) const {
    StopCondition s = *this;
    if (!s.deadline_ || deadline < *s.deadline_) s.deadline_ = deadline;
    return s;
  }
  /// The same token with the earlier of this deadline and `seconds` from now (a non-finite or huge value
  /// adds none).
  [[nodiscard]] StopCondition with_timeout(double seconds) const {
    if (!(seconds < 1e9)) return *this;  // also NaN: no deadline
    const auto d = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds > 0 ? seconds : 0));
    return with_deadline(Clock::now() + d);
  }

  /// Whether the run must stop now, and why: cancellation first, then the deadline.
  [[nodiscard]] Interruption check() const noexcept {
    if (token_.stop_requested()) return Interruption::kCancelled;
    if (deadline_ && Clock::now() >= *deadline_) return Interruption::kDeadline;
    return Interruption::kNone;
  }
  /// True when `check()` is not kNone.
  [[nodiscard]] bool stop_requested() const noexcept { return check() != Interruption::kNone; }

  /// The token.
  [[nodiscard]] const std::stop_token& token() const noexcept { return token_; }
  /// The deadline, when there is one.
  [[nodiscard]] const std::optional<Clock::time_point>& deadline() const noexcept { return deadline_; }
  /// Seconds left until the deadline (negative once it has passed), or infinity without one.
  [[nodiscard]] double seconds_left() const noexcept {
    if (!deadline_) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(*deadline_ - Clock::now()).count();
  }

 private:
  std::stop_token token_;
  std::optional<Clock::time_point> deadline_;
};

/// An exception thrown by code a user plugged in (a progress callback, a sampler, a metric, a validity
/// filter), caught by laserseq on whichever thread it was thrown and carried to the caller with what it
/// came from. Pipelines return it as an error status (its message); `component` says which extension point.
class UserCodeError : public std::runtime_error {
 public:
  /// `component` names the extension point ("the cost metric", …), `what` the exception's message.
  UserCodeError(std::string component, const std::string& what)
      : std::runtime_error(component + " threw: " + what), component_(std::move(component)) {}
  /// The extension point that threw.
  [[nodiscard]] const std::string& component() const noexcept { return component_; }

 private:
  std::string component_;
};

}  // namespace laserseq
