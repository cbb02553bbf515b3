#pragma once
/// A GA run's complete state on disk: written atomically after every generation, checksummed,
/// tagged with the program version and the configuration hash, so that a resume continues
/// bit for bit and a foreign, truncated or corrupted file is refused, never silently used.

#include <filesystem>
#include <string>
#include <string_view>

#include "vssga/ga/ga_state.hpp"

namespace vssga::app {

/// Writes `state` to `path` (temporary name, then rename).
void write_checkpoint(const std::filesystem::path& path, const ga::GaState& state,
                      const std::string& config_hash);

/// Reads a checkpoint written by write_checkpoint. Throws core::InputError naming the file for
/// a bad checksum, another version or another configuration hash, or malformed content.
/// The state is parsed, not checked against a GA configuration: see
/// ga::GeneticAlgorithm::check_compatible.
[[nodiscard]] ga::GaState read_checkpoint(const std::filesystem::path& path,
                                          const std::string& config_hash);

/// read_checkpoint on text already in memory; `name` is the field of the errors.
[[nodiscard]] ga::GaState parse_checkpoint(std::string_view text, const std::string& name,
                                           const std::string& config_hash);

/// The file text of a checkpoint whose state line is `state_json` (header with format,
/// version, configuration hash and the state's checksum). For tools and fuzzing.
[[nodiscard]] std::string checkpoint_file_text(std::string_view state_json,
                                               const std::string& config_hash);

}  // namespace vssga::app
