#pragma once
/// Standard output carries a command's data (JSON, CSV, TOML, reports): a write that fails
/// there (a full disk, /dev/full, a closed pipe) must fail the command, not vanish.

namespace vssga::app {

/// Flushes and closes standard output and checks every step. Throws core::InputError
/// ("standard output", "a writable output", "<errno text>") when anything written to it was
/// lost. Called once, when a command has finished.
void finish_standard_output();

}  // namespace vssga::app
