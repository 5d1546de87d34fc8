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
//   target_object("Dust the shelf above the TV in the living room with yellow and blue walls",
//                 {"dust", "shelf", "tv", "living room", "yellow", "blue wall"}) -> "shelf"
//
// The rule: of the landmarks that are no place (a room, a level or floor, a hallway, stairs)
// and no action or modifier taken for a noun (a single word that is a chore's verb, or is
// followed by a determiner, "up" or "and": "clean the", "pick up", "black and white"), the
// first mentioned after the instruction's first chore verb ("clean", "dust", "look"; not "go",
// "walk" or "find"), else the first after its first "and", else the first; with none, the last
// landmark; "" for no landmarks. (The chore verb came from REVERIE train, where it names the
// target's label more often: 75.9 % of its instructions against 68.9 % without it.)
#include <string>
#include <string_view>
#include <vector>

namespace travel {

std::string target_object(std::string_view instruction, const std::vector<std::string>& landmarks);

// The landmark the instruction names right after the target, which places it ("remove the
// trinket from the shelf" -> "shelf"); "" when the target is the last or not a landmark.
std::string target_anchor(const std::vector<std::string>& landmarks, const std::string& target);

// Whether a landmark names a place rather than an object ("laundry room", "second floor", "hallway").
bool names_a_place(std::string_view landmark);

}  // namespace travel
