#pragma once
/// How a message shows a path that a user gave: quoted, and, when very long, shortened in the
/// middle so that the cause printed after it (No such file, File name too long) survives the
/// length limit of core::InputError's parts.

#include <string>
#include <string_view>

namespace vssga::app {

/// "\"<path>\"", or for a path over 160 bytes its first 100 and last 40 bytes around
/// "...(N bytes)...".
[[nodiscard]] std::string quoted_path(std::string_view path);

}  // namespace vssga::app
