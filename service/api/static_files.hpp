#pragma once
// Which file under the dashboard's directory a request names, if any. Refused: any segment that is
// empty inside the path, ".", "..", or starts with '.', or holds a '/', '\' or NUL after decoding; and
// any path whose real location (symlinks resolved) is not inside the web root. "/" and a trailing '/'
// mean index.html.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plumbline::service {

std::optional<std::filesystem::path> resolve_static_file(const std::filesystem::path& web_root,
                                                         const std::vector<std::string>& segments);

/// The Content-Type of a file by its extension.
std::string_view mime_type_of(const std::filesystem::path& file);

}  // namespace plumbline::service
