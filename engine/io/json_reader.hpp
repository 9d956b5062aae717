// Reads JSON text into a Json value (json_writer.hpp): what the tools write (report.json,
// scenes.json), read back by the tools that sum runs up. Objects keep their order; numbers are
// doubles, as the writer's are.
#pragma once

#include <string>

#include "io/json_writer.hpp"

namespace nlos {

// The JSON value of `text`; throws InputError naming `source` and the line of the first
// thing that is not JSON (or trailing text after the value).
Json parse_json(const std::string& text, const std::string& source);

// The JSON value of the file at `path`; InputError if it cannot be read or is not JSON.
Json read_json_file(const std::string& path);

}  // namespace nlos
