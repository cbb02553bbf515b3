#pragma once
/// What vssga takes from its environment, checked where it is read: a fault there (a TMPDIR
/// that does not exist) is the environment's, named like bad input (core::InputError, exit
/// status 2), never a failure reported as a bug.
///
/// What vssga reads: TMPDIR (verify's scratch runs), PATH (finding gnuplot; none found is a
/// warning), VSSGA_GNUPLOT_TIMEOUT_S (a bad value is a warning and the default), and the MPI
/// launchers' variables (whether it was started by mpirun). It reads no HOME and no locale:
/// numbers are read and written by std::from_chars and fmt, which do not depend on LANG or
/// LC_ALL, so a bad or missing locale changes nothing.

#include <filesystem>

namespace vssga::app {

/// The directory for temporary files: $TMPDIR, or /tmp when TMPDIR is unset or empty.
/// Throws core::InputError("TMPDIR", "a writable directory for temporary files ...", the
/// path and the reason) when it does not exist, is not a directory, or cannot be written.
[[nodiscard]] std::filesystem::path temporary_directory();

}  // namespace vssga::app
