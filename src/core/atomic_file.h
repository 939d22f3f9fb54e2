#pragma once
/// The one way Penumbra writes a file: into a fresh temporary file beside the target (same folder, so the
/// rename stays on one file system and is atomic), then renamed over it. A reader, or a crash, sees the
/// old file or the whole new one, never part of it; on failure the temporary is removed and nothing new
/// is left under the target's name.
#include <functional>
#include <string>
#include <string_view>

namespace penumbra {

/// Calls `write(tmp)`, which must create the whole file at path `tmp` (it exists, empty, when called:
/// libraries that open by name may truncate it), then renames tmp to `path`. Throws OutputError(path)
/// when the temporary cannot be created, when `write` throws (any exception, its what() in the message)
/// or when the rename fails; the temporary is then removed. The temporary's name is hidden and unique
/// per process and call: "<folder>/.<file>.tmp-<pid>-<n>".
void writeFileAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

/// Writes `bytes` to `path` atomically (as above), checking every byte reached the file.
void writeFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace penumbra
