#pragma once
// A text for people as data: an English template with %1..%9 and its arguments, so that a GUI
// can translate the template and put the arguments back (widgets/common/core_text), while
// tofcli prints str(). An argument is itself a Text: a nested template ("at %1 and %2") or data
// as it is (a path, a number, a name: Text::verbatim, never translated).
//   Text t("%1 frames without depth", {Text::verbatim("3")});  t.str() == "3 frames without depth"
// Core has no Qt, so the templates are marked for lupdate where the GUI lists them
// (widgets/common/core_text.cpp); a template missing there is shown in English, no worse.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace tof {

struct Text {
  std::string id;          ///< the English template, or the data itself when `literal`
  std::vector<Text> args;  ///< %1, %2, ...
  bool literal = false;    ///< data, not to be translated

  Text() = default;
  Text(std::string templ, std::vector<Text> arguments = {}) : id(std::move(templ)), args(std::move(arguments)) {}
  Text(const char* templ) : id(templ) {}
  static Text verbatim(std::string data) {
    Text t(std::move(data));
    t.literal = true;
    return t;
  }
  bool empty() const { return id.empty(); }

  /// In English, the arguments put in in one pass (a "%2" inside an argument stays as it is).
  std::string str() const {
    if (literal) return id;
    std::string out;
    for (std::size_t i = 0; i < id.size(); ++i) {
      const char c = id[i];
      if (c == '%' && i + 1 < id.size() && id[i + 1] >= '1' && id[i + 1] <= '9') {
        const std::size_t k = static_cast<std::size_t>(id[i + 1] - '1');
        if (k < args.size()) {
          out += args[k].str();
          ++i;
          continue;
        }
      }
      out += c;
    }
    return out;
  }
};

}  // namespace tof
