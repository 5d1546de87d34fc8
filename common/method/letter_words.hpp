#pragma once
// An instruction's words as the method's cue readers see them: lower-case runs of ASCII
// letters; everything else separates words ("Turn left, then go up-stairs." -> turn left then
// go up stairs).
#include <string>
#include <string_view>
#include <vector>

namespace travel {

std::vector<std::string> letter_words(std::string_view text);

}  // namespace travel
