#pragma once
/// `vssga sweep merge`: the runs of several directories of one sweep (shards, other machines)
/// copied into one sweep directory.

#include <cstddef>
#include <filesystem>
#include <vector>

namespace vssga::app {

/// `vssga sweep merge`: the union of the results (and run directories) of `inputs`, which
/// must hold the same plan, written into `out` as one sweep directory. Returns the number of
/// runs of the plan that none of the inputs finished.
/// Everything is checked before anything is written into `out`: the inputs' plans and results,
/// every run directory to copy (directories and regular files only: a symbolic link, FIFO,
/// socket or device is refused by name, never followed or read), and `out` itself (a sweep of
/// another plan is refused unless `force`). A copy that fails leaves no temporary directory;
/// leftovers of killed merges are removed under the lock. Throws core::InputError for all of
/// these, and for file system errors (naming the path).
std::size_t merge_sweeps(const std::filesystem::path& out,
                         const std::vector<std::filesystem::path>& inputs, bool quiet,
                         bool force = false);

}  // namespace vssga::app
