#pragma once
// The room an instruction ends in, and how strongly a viewpoint's captions show it: "walk into
// the kitchen" names the goal's room, and a kitchen's captions name a kitchen or a stove.
//
//   goal_room("Walk past the sofa and into the kitchen.")        -> "kitchen"
//   goal_room("Exit the bedroom and stop by the stairs.")        -> "" (a room left, not entered)
//   goal_room("Go through the bathroom door. Stop there.")       -> "" (a door, not the room)
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/env/observations.hpp"

namespace travel {

inline constexpr size_t kRoomKinds = 14;
// The room kinds, in the order of RoomCounts: "bedroom", "bathroom", "kitchen", "living", ...
const std::array<std::string_view, kRoomKinds>& room_kinds();
// The index of `kind` in room_kinds(); throws travel::Error naming it when it is none.
size_t room_kind_index(std::string_view kind);

// The room kind named last in the instruction's last sentence (or the one before, when the
// last is a short "Stop there." naming none), unless it is left, passed or only a door there;
// "" when there is none.
std::string goal_room(std::string_view instruction);

// Per room kind, how many of a viewpoint's 24 captions name the room or an object typical of
// it (a stove for a kitchen, a bed for a bedroom).
using RoomCounts = std::array<uint8_t, kRoomKinds>;
RoomCounts room_counts(const NodeObservation& observation);

// The evidence a count gives, 0 to 1: three captions or more are as good as all of them.
inline double room_evidence(int captions) { return captions >= 3 ? 1.0 : captions / 3.0; }

}  // namespace travel
