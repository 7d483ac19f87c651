#pragma once
// Small pieces every writer of outputs shares (the world's report, the campaign's aggregation, the
// planner's k-sweep picture): XML text escaping for SVG, "nice" axis steps, and writing a whole
// file or throwing.
#include <filesystem>
#include <string>

namespace swarmnet {

/// `s` with & < > " ' replaced by their XML entities.
std::string xmlEscape(const std::string& s);

/// 1, 2 or 5 times a power of ten, giving about `count` intervals over `span`.
double niceStep(double span, double count);

/// Creates `dir` (with parents) if needed. Throws std::runtime_error naming it when it cannot be
/// created or is not a directory.
void ensureDirectory(const std::filesystem::path& dir);

/// Writes `content` to `path` (binary, truncating). Throws std::runtime_error naming the path
/// that could not be opened or written.
void writeFile(const std::filesystem::path& path, const std::string& content);

} // namespace swarmnet
