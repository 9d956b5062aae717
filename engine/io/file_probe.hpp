// Recognises a file's container from its first bytes, never from its name.
#pragma once

#include <string>

namespace nlos {

enum class FileKind { Mat5, Mat73, Hdf5, Npy, Text, Unknown };

// Throws InputError if the file is missing or unreadable.
FileKind probe_file(const std::string& path);
const char* file_kind_name(FileKind kind);

}  // namespace nlos
