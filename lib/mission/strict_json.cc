#include "mission/strict_json.h"

#include <set>
#include <string>
#include <vector>

namespace swarmproof {
namespace {

using nlohmann::json;

// nlohmann/json keeps the last of two equal keys; a mission file must not
// mean something its author did not see, so repeated keys are found while
// parsing. Not with parse()'s callback: after every object, nlohmann's
// callback parser scans the whole enclosing array for a discarded element,
// which makes a mission of n operations cost n^2 / 2 steps (100k operations:
// 2 s). This SAX handler builds the same document with nlohmann's own DOM
// builder and keeps the keys of each open object, in one pass.
class StrictDomBuilder {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  explicit StrictDomBuilder(json& doc) : dom_(doc, /*allow_exceptions=*/true) {}

  const std::string& duplicate() const { return duplicate_; }

  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& text) { return dom_.number_float(v, text); }
  bool string(string_t& v) { return dom_.string(v); }
  bool binary(binary_t& v) { return dom_.binary(v); }
  bool start_object(std::size_t n) {
    open_objects_.emplace_back();
    return dom_.start_object(n);
  }
  bool key(string_t& k) {
    if (!open_objects_.back().insert(k).second && duplicate_.empty()) duplicate_ = k;
    return dom_.key(k);
  }
  bool end_object() {
    open_objects_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) { return dom_.start_array(n); }
  bool end_array() { return dom_.end_array(); }
  template <typename Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    return dom_.parse_error(position, token, e);  // throws e
  }

 private:
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<std::set<std::string>> open_objects_;
  std::string duplicate_;
};

}  // namespace

Result<json> ParseStrictJson(std::string_view text) {
  json doc;
  StrictDomBuilder builder(doc);
  try {
    json::sax_parse(text.begin(), text.end(), &builder);
  } catch (const json::exception& e) {
    // Not only parse_error: a number too large for a double (1e400) throws
    // out_of_range. e.what() carries the byte position, which is what a
    // reader needs.
    std::string what = e.what();
    if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    return Error::InvalidArgument("not valid JSON: " + what);
  }
  if (!builder.duplicate().empty()) {
    return Error::InvalidArgument("field \"" + builder.duplicate() + "\" appears twice in one object");
  }
  return doc;
}

}  // namespace swarmproof
