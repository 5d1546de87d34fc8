#pragma once
// Text from data made safe inside HTML elements and quoted attributes.
#include <string>

namespace travel::report {

// & < > " ' become entities; bytes that are not valid UTF-8 become U+FFFD.
std::string html_escape(const std::string& text);

}  // namespace travel::report
