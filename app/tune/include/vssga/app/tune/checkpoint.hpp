#pragma once
/// A run's complete state on disk: written atomically after a generation, at most every
/// kCheckpointInterval (see tune_runner.cpp), checksummed, tagged with the program version and the
/// configuration hash, so that a resume continues bit for bit and a foreign, truncated or corrupted
/// file is refused, never silently used.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>

#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

/// The default shortest wall time between two checkpoints of a running case (tune's
/// `--checkpoint-interval`, TuneRunOptions::checkpoint_interval). A checkpoint holds the whole
/// state (cache and history included), so writing one after every generation of a default run
/// costs about 5 % of it (bench/README.md); every 2 s it costs well under 1 %. A `kill -9` loses
/// at most 2 s and a generation (a baseline: and up to a population's worth of evaluations,
/// which it waits for besides). A case still writes one when it starts, when it finishes and
/// when it stops; the results are the same bits whichever checkpoint a resume starts from.
inline constexpr std::chrono::milliseconds kCheckpointInterval{2000};

/// The wait after a checkpoint, in multiples of the time its write took: a checkpoint holds
/// the whole evaluation cache, which grows with the run, so a fixed interval would write
/// bytes that grow with the square of the run (10^6 evaluations of a 0.1 s motion: 7.85 GB).
inline constexpr int kCheckpointWriteFactor = 10;

/// The checkpoint policy of a running case, a pure function: whether the next checkpoint is
/// due `since_last` after the end of the last one, whose write took `last_write`. Due once
/// both `interval` and kCheckpointWriteFactor x `last_write` have passed; an interval of zero
/// is one after every generation (what was asked). So with an interval > 0 each write is
/// followed by at least ten times its time of computing: the writes of a case take at most a
/// tenth of its computing time plus its last (largest) write, and the bytes written grow
/// linearly with the run: at most the disk's write speed times a tenth of the computing time,
/// plus the last checkpoint's size.
[[nodiscard]] constexpr bool checkpoint_due(std::chrono::nanoseconds since_last,
                                            std::chrono::nanoseconds last_write,
                                            std::chrono::milliseconds interval) noexcept {
  if (interval.count() <= 0) return true;
  return since_last >= interval && since_last >= last_write * kCheckpointWriteFactor;
}

/// What a checkpoint belongs to: one case of one configuration. Reading refuses a checkpoint
/// of anything else (another configuration, or a file copied from another case).
struct CheckpointOwner {
  std::string config_hash;
  int case_number = 0;
};

/// What a checkpoint holds: the run as a GA state and, for a pagmo baseline, the state that the
/// baselines plugin needs beside it to continue (opaque here; written by the plugin). A VSS-GA
/// run has none: its checkpoint then has no "baseline" field, byte for byte as before.
struct CheckpointContents {
  ga::GaState state;
  std::string baseline_state;
};

/// Writes `state` and, when not empty, `baseline_state` to `path` (temporary name, then rename).
void write_checkpoint(const std::filesystem::path& path, const ga::GaState& state,
                      const CheckpointOwner& owner, std::string_view baseline_state = {});

/// Reads a checkpoint written by write_checkpoint. Throws core::InputError naming the file for
/// a bad checksum, another version, another configuration hash or case, or malformed content.
/// The state is parsed, not checked against a GA configuration: see
/// ga::GeneticAlgorithm::check_compatible.
[[nodiscard]] ga::GaState read_checkpoint(const std::filesystem::path& path,
                                          const CheckpointOwner& owner);
/// read_checkpoint, keeping the baseline state too.
[[nodiscard]] CheckpointContents read_checkpoint_contents(const std::filesystem::path& path,
                                                          const CheckpointOwner& owner);

/// read_checkpoint on text already in memory; `name` is the field of the errors.
[[nodiscard]] ga::GaState parse_checkpoint(std::string_view text, const std::string& name,
                                           const CheckpointOwner& owner);
/// parse_checkpoint, keeping the baseline state too.
[[nodiscard]] CheckpointContents parse_checkpoint_contents(std::string_view text,
                                                           const std::string& name,
                                                           const CheckpointOwner& owner);

/// The file text of a checkpoint whose state line is `state_json` (header with format,
/// version, configuration hash and the state's checksum). For tools and fuzzing.
[[nodiscard]] std::string checkpoint_file_text(std::string_view state_json,
                                               const CheckpointOwner& owner);

}  // namespace vssga::app
