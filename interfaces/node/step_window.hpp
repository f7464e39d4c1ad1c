// A lockstep node's samples of one topic, kept by the step they belong to: the node takes
// exactly the sample of the step it is at (by its sample time), never "the latest one to
// arrive", so that samples from outside the rig, late copies or a flood cannot stand in for it
// or push it out (docs/icd.md, "Lockstep"). Fixed storage, no allocation, no clock.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace hil::node {

/// How StepWindow::Put judged a sample.
enum class StepAdmission : std::uint8_t {
  kAccepted,     ///< kept for its step
  kDuplicate,    ///< its step already has a sample (the first one stays)
  kOffGrid,      ///< its sample time is not a step of this topic (not a multiple of the grid)
  kOutOfWindow,  ///< its step is older than the ones still needed, or too far ahead
};

/// Samples of type T (with sample_time_ns) for the steps [first_needed, first_needed + N*grid):
/// a step is sample_time_ns / step_ns, and this topic has samples every `grid_steps` steps.
template <typename T, std::size_t N>
class StepWindow {
 public:
  /// `step_ns`: the lockstep step; `grid_steps`: the topic's period in steps (1: every step).
  StepWindow(std::int64_t step_ns, std::int64_t grid_steps) : step_ns_(step_ns), grid_(grid_steps) { steps_.fill(-1); }

  /// Keeps `s` for its step if it is one the window waits for; says why not otherwise.
  StepAdmission Put(const T& s) {
    if (s.sample_time_ns < 0 || s.sample_time_ns % step_ns_ != 0) return Count(StepAdmission::kOffGrid);
    const std::int64_t step = s.sample_time_ns / step_ns_;
    if (step % grid_ != 0) return Count(StepAdmission::kOffGrid);
    if (step < first_needed_ || step >= first_needed_ + static_cast<std::int64_t>(N) * grid_)
      return Count(StepAdmission::kOutOfWindow);
    const std::size_t slot = Slot(step);
    if (steps_[slot] == step) return Count(StepAdmission::kDuplicate);
    samples_[slot] = s;
    steps_[slot] = step;
    return StepAdmission::kAccepted;
  }

  /// The sample of `step`, or nullptr if it has not arrived (or is not one the window keeps).
  const T* At(std::int64_t step) const {
    if (step < first_needed_ || step % grid_ != 0) return nullptr;
    const std::size_t slot = Slot(step);
    return steps_[slot] == step ? &samples_[slot] : nullptr;
  }

  /// Steps before `step` are not needed again: the window moves on (their samples are dropped).
  void Release(std::int64_t step) {
    if (step > first_needed_) first_needed_ = step;
  }

  /// The first step the window still keeps.
  std::int64_t first_needed() const { return first_needed_; }
  /// Samples refused, by reason (kAccepted: 0).
  std::uint64_t refused(StepAdmission a) const { return refused_[static_cast<std::size_t>(a)]; }
  /// Every sample refused: input that is not of a step this node waits for.
  std::uint64_t refused() const { return refused_[1] + refused_[2] + refused_[3]; }

 private:
  std::size_t Slot(std::int64_t step) const {
    return static_cast<std::size_t>((step / grid_) % static_cast<std::int64_t>(N));
  }
  StepAdmission Count(StepAdmission a) {
    ++refused_[static_cast<std::size_t>(a)];
    return a;
  }

  std::int64_t step_ns_, grid_;
  std::int64_t first_needed_ = 0;
  std::array<T, N> samples_{};
  std::array<std::int64_t, N> steps_{};
  std::array<std::uint64_t, 4> refused_{};
};

}  // namespace hil::node
