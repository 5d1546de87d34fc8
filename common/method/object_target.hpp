#pragma once
// The object a REVERIE instruction asks for, from its landmarks: "Go to the entryway and clean
// the coffee table" names a place (the entryway) and then the target (the coffee table).
//
//   target_object("Go to the entryway and clean the coffee table", {"entryway", "coffee table"})
//       -> "coffee table"
//   target_object("Go to the laundry room on level 1 and remove the trinket from the shelf",
//                 {"laundry room", "level", "trinket", "shelf"}) -> "trinket"
//   target_object("Clean the sink in the bathroom", {"sink", "bathroom"}) -> "sink"
//
// The rule: of the landmarks that are no place (a room, a level or floor, a hallway, stairs)
// and no action or modifier taken for a noun (a single word that is a chore's verb, or is
// followed by a determiner, "up" or "and": "clean the", "pick up", "black and white"), the
// first mentioned after the instruction's first "and", else the first; with none, the last
// landmark; "" for no landmarks.
#include <string>
#include <string_view>
#include <vector>

namespace travel {

std::string target_object(std::string_view instruction, const std::vector<std::string>& landmarks);

// Whether a landmark names a place rather than an object ("laundry room", "second floor", "hallway").
bool names_a_place(std::string_view landmark);

}  // namespace travel
