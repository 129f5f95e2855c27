#pragma once
// Reading a scene file's text whole, decompressing `.xz` files in memory (the Conference scene is
// stored compressed), with one-line InputErrors naming the file.
#include <filesystem>
#include <string>
#include <string_view>

namespace oqbench {

// The file's bytes; for a name ending in ".xz" (any case) the decompressed bytes.
// Throws oqbench::InputError "<path>: ..." when the file is missing, unreadable or corrupt.
std::string read_text_file(const std::filesystem::path& path);

// Decompresses an xz stream (concatenated streams allowed); `what` names the data in errors.
std::string decompress_xz(std::string_view compressed, const std::string& what);

}  // namespace oqbench
