#pragma once
// Writes a file whole or not at all: content goes to "<path>.tmp.<pid>" and is renamed
// over the target only once it has been written and flushed.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string_view>

namespace grancal {

// Calls write(stream) on a temporary file next to path, then renames it to path.
// Throws grancal::Error (naming the path) if the file cannot be written.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace grancal
