// Output files are written whole or not at all: to a temporary file beside
// the target, then renamed over it (rename is atomic on POSIX file systems).
#ifndef AEROFIT_CORE_ATOMIC_FILE_H_
#define AEROFIT_CORE_ATOMIC_FILE_H_

#include <functional>
#include <string>

namespace aerofit {

// Writes `content` to `path` atomically; "-" writes to stdout. Throws
// InputError naming the path if the directory cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

// For files written by a library (a PNG, a video): `write` receives a
// temporary path in the target's directory, with the target's extension, and
// writes the file there; it is renamed to `path` only if `write` returns
// normally. The temporary file is removed on failure.
void WriteWithTemporary(const std::string& path,
                        const std::function<void(const std::string&)>& write);

}  // namespace aerofit

#endif  // AEROFIT_CORE_ATOMIC_FILE_H_
