#pragma once
// The names a run turns into file and folder names under --out (the scene name, a prefix of every
// image; the config name, a part of the default run folder): each must be one file-name component,
// so that a run writes only under its folder (docs/reliability.md, "Runs write only under --out").
#include <string>
#include <string_view>

namespace oqbench {

// Why `name` cannot be one file-name component, or "" when it can: it is empty, is "." or "..",
// holds a path separator ('/' or '\'), a control character (bytes 0x00-0x1f and 0x7f), or is over
// kMaxNameBytes long.
std::string path_name_problem(std::string_view name);

// `name` for a one-line message: control characters as \xNN.
std::string printable_name(std::string_view name);

// Room under NAME_MAX (255) for what is appended to a name (e.g. "-embree-packet16-frame-vs-groundtruth-direct-f0000.exr").
inline constexpr std::size_t kMaxNameBytes = 160;

}  // namespace oqbench
