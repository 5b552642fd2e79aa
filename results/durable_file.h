#pragma once
// File-system steps that make store creation and rebuilding atomic and durable:
// build next to the target, fsync, rename, fsync the folder. Failures raise
// InputError naming the file and the operating system's reason.
#include <cstdint>
#include <string>
#include <string_view>

namespace stancesweep::results {

// "<path>.<purpose>-<pid>-<n>": unique within this machine, in the same folder
// (so the final rename never crosses file systems).
std::string sibling_temp_path(const std::string& path, std::string_view purpose);

// Creates a new file (failing if it exists) with mode 0666 less the umask;
// returns its descriptor, opened read-write.
int create_exclusive(const std::string& path);

void sync_descriptor(int fd, const std::string& path);
void sync_parent_directory(const std::string& path);

// Atomic renames; the first refuses to replace an existing file.
void rename_without_replacing(const std::string& from, const std::string& to);
void rename_replacing(const std::string& from, const std::string& to);

std::string parent_directory(const std::string& path);
std::uint64_t available_bytes(const std::string& directory);

}  // namespace stancesweep::results
