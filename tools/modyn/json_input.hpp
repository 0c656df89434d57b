#pragma once
// Reading the CLI's JSON input files (states, IK targets): nlohmann's parse
// errors become InputErrors that name the file and say what is wrong.
#include <nlohmann/json.hpp>
#include <string>

namespace modyn::cli {

// Parse `text`, read from `source` (used in messages). Throws InputError for
// malformed JSON (with the byte position) and for numbers out of the range of
// a double.
nlohmann::json parseJson(const std::string& text, const std::string& source);

}  // namespace modyn::cli
