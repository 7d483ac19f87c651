#pragma once
// The one output library's common half: what every writer of outputs shares (the world's report,
// the campaign's aggregation, the planner's route files and k-sweep picture). Numbers as text,
// independent of the C and C++ locales (std::to_chars), XML text escaping for SVG, "nice" axis
// steps, and writing a whole file or throwing. The SVG element writer is svg_writer.hpp.
#include <filesystem>
#include <string>

namespace swarmnet {

/// Like printf("%.17g"): 17 significant digits, an exact round trip through strtod.
std::string g17(double v);

/// Like printf("%.*g", digits, v) in the C locale (also what an ostream of default precision 6
/// writes for digits = 6).
std::string general(double v, int digits);

/// Fixed-point with `decimals` digits, never "-0" ("-0.00" is "0.00"); `if_not_finite` for NaN
/// and infinities (each writer says what a missing number looks like in its file).
std::string fixed(double v, int decimals, const char* if_not_finite);

/// `v` rounded to `digits` significant digits (the shortest text of the result is what a JSON
/// dump writes, so long series stay small); -0 becomes 0. Not finite: `v` itself.
double roundSignificant(double v, int digits);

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
