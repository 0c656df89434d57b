#include "json_input.hpp"

#include "cli_common.hpp"

namespace modyn::cli {

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                     e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // The only range error of parsing: a number beyond the range of a double
    // ("number overflow parsing '1e400'"). Quote the number, not the library.
    const std::string what = e.what();
    const std::string marker = "parsing '";
    const size_t begin = what.find(marker);
    const size_t end = begin == std::string::npos ? begin : what.find('\'', begin + marker.size());
    const std::string number =
        end == std::string::npos ? std::string()
                                 : what.substr(begin + marker.size(), end - begin - marker.size());
    throw InputError(source + ": the number " + (number.empty() ? std::string() : number + " ") +
                     "is out of the range of a double (magnitude at most 1.8e308)");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": cannot read the JSON: " + e.what());
  }
}

}  // namespace modyn::cli
