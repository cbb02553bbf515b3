#pragma once
/// One case of a tuning run in progress, whatever optimises it: the VSS-GA (GaCase) or a pagmo
/// baseline (the plugin's case, algorithm_choice.hpp). The case loop (case_loop.hpp) drives
/// every one the same way: one generation per step(), a stop request honoured between two, a
/// checkpoint of state() and saved_state(), and a resume from that checkpoint that continues
/// exactly.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

class TuningCase {
 public:
  using Observer = std::function<void(const ga::GenerationRecord&)>;

  virtual ~TuningCase() = default;
  /// The run so far as a GA state, so that the run directory and the checkpoint are written
  /// by the same code for every optimiser: one history record per generation, best-so-far,
  /// counts, and generation 0's population (the VSS-GA's initial one).
  [[nodiscard]] virtual const ga::GaState& state() const = 0;
  /// What a checkpoint needs besides state() to continue this case; opaque to tune. Empty for
  /// the VSS-GA, whose checkpoint then has no "baseline" field.
  [[nodiscard]] virtual std::string saved_state() const = 0;
  /// True when the case has run its last generation (a baseline: when no further generation
  /// fits the budget, or pagmo stopped evaluating).
  [[nodiscard]] virtual bool finished() const = 0;
  /// Runs one generation; `observer` gets its record. Throws std::logic_error when finished().
  virtual void step(const Observer& observer) = 0;
  /// (name, value) pairs for best.json "baseline": what pagmo ran (algorithm, pagmo version,
  /// parameters, generations, evaluations); empty for the VSS-GA.
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::string>> info() const = 0;
};

}  // namespace vssga::app
