#pragma once
/// Creating the directory a command writes into, with a clear error when it cannot.

#include <filesystem>
#include <string>

namespace vssga::app {

/// Creates `path` (and parents). An existing non-empty directory is accepted only when
/// `allow_existing`; otherwise core::InputError naming `argument` suggests --force. A path
/// that exists as a file, or that cannot be created or written, is refused naming the reason.
std::filesystem::path prepare_output_directory(const std::string& path,
                                               const std::string& argument, bool allow_existing);

}  // namespace vssga::app
