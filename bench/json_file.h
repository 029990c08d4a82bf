#pragma once
// Reading the JSON files a user gives (configs, sweep specs, sweep.json) strictly: a folder
// given as a file, and a key an object names twice (which nlohmann::json would silently take
// the last value of), are std::invalid_argument errors naming the file.

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ocean::bench {

/// Opens `path` for reading; "PATH: is a folder, not WHAT" or "PATH: cannot open WHAT" else.
inline std::ifstream open_input(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument(path + ": is a folder, not " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open " + what);
  return in;
}

/// Parses `in` as JSON (Json: nlohmann::json or nlohmann::ordered_json). A key given twice in
/// one object is a std::invalid_argument "SOURCE: duplicate key 'K'" (with the object's own
/// key when it is nested); a syntax error is the parser's Json::exception.
template <class Json>
Json parse_json_strict(std::istream& in, const std::string& source) {
  struct Object {
    std::string name;  // the key it is the value of ("" at the top or in a list)
    std::set<std::string> keys;
  };
  std::vector<Object> open;
  std::string last_key;
  auto check = [&](int, typename Json::parse_event_t event, Json& parsed) {
    using Event = typename Json::parse_event_t;
    if (event == Event::object_start) {
      open.push_back({last_key, {}});
      last_key.clear();
    } else if (event == Event::object_end || event == Event::array_end) {
      if (event == Event::object_end && !open.empty()) open.pop_back();
      last_key.clear();
    } else if (event == Event::array_start) {
      last_key.clear();
    } else if (event == Event::key) {
      last_key = parsed.template get<std::string>();
      if (!open.empty() && !open.back().keys.insert(last_key).second)
        throw std::invalid_argument(
            source + ": duplicate key '" + last_key + "'" +
            (open.back().name.empty() ? "" : " in '" + open.back().name + "'") +
            " (each key once: JSON would silently keep the last value)");
    } else if (event == Event::value) {
      last_key.clear();
    }
    return true;
  };
  return Json::parse(in, check);
}

}  // namespace ocean::bench
