#!/usr/bin/env python3
"""Writes the bundled demo world (data/demo) in the layout of a real data root.

One small house, "demo_house": bedroom, hallway, bathroom, living room, dining room, kitchen and
a staircase to a landing, 17 viewpoints. Each viewpoint gets captions for the 8 heading sectors
(what a captioning model might say, the room's furniture, glimpses of the neighbouring rooms)
and annotated objects; episodes are R2R-style instructions with their shortest ground-truth
paths, and REVERIE-style ones (reverie/REVERIE_val_seen.json) that name a room and a target
object seen from the goal. Deterministic: running it again rewrites the same files.

    python3 tools/demo_world/make_demo_world.py data/demo
"""
import heapq
import json
import math
import os
import sys

SCAN = "demo_house"

# viewpoint: (room, x, y, z)
VIEWPOINTS = {
    "bed_1": ("bedroom", 0, 0, 0), "bed_2": ("bedroom", 2, 0, 0),
    "hall_1": ("hallway", 4, 0, 0), "hall_2": ("hallway", 6, 0, 0),
    "hall_3": ("hallway", 8, 0, 0), "hall_4": ("hallway", 10, 0, 0),
    "bath_1": ("bathroom", 6, 2.5, 0),
    "living_1": ("living room", 4, -2.5, 0), "living_2": ("living room", 4, -5, 0),
    "living_3": ("living room", 6.5, -5, 0),
    "dining_1": ("dining room", 9, -5, 0),
    "kitchen_1": ("kitchen", 10, -2.5, 0), "kitchen_2": ("kitchen", 12.5, -2.5, 0),
    "stairs_1": ("staircase", 12.5, 0, 0), "stairs_2": ("staircase", 12.5, 1.5, 1.5),
    "landing_1": ("landing", 12.5, 3, 3), "office_1": ("office", 10, 3, 3),
}
EDGES = [("bed_1", "bed_2"), ("bed_2", "hall_1"), ("hall_1", "hall_2"), ("hall_2", "hall_3"),
         ("hall_3", "hall_4"), ("hall_2", "bath_1"), ("hall_1", "living_1"), ("living_1", "living_2"),
         ("living_2", "living_3"), ("living_3", "dining_1"), ("dining_1", "kitchen_1"),
         ("hall_4", "kitchen_1"), ("kitchen_1", "kitchen_2"), ("hall_4", "stairs_1"),
         ("stairs_1", "stairs_2"), ("stairs_2", "landing_1"), ("landing_1", "office_1")]

FURNITURE = {
    "bedroom": ["bed", "lamp", "dresser", "pillow"],
    "hallway": ["door", "rug", "picture", "ceiling light"],
    "bathroom": ["sink", "toilet", "mirror", "bathtub"],
    "living room": ["couch", "coffee table", "television", "armchair"],
    "dining room": ["dining table", "chair", "chandelier", "cabinet"],
    "kitchen": ["refrigerator", "stove", "kitchen counter", "microwave"],
    "staircase": ["stairs", "railing", "banister", "window"],
    "landing": ["railing", "plant", "window", "door"],
    "office": ["desk", "office chair", "bookshelf", "computer"],
}

EPISODES = [  # (path_id, start, goal, three instructions)
    (101, "bed_1", "bath_1", [
        "Walk out of the bedroom into the hallway and turn left into the bathroom. Stop next to the sink.",
        "Leave the bedroom, go down the hallway and enter the bathroom on the left.",
        "Exit the bedroom past the bed, walk along the hallway and stop in the bathroom by the mirror."]),
    (102, "bed_2", "kitchen_2", [
        "Go out of the bedroom and walk down the hallway to the end. Turn right into the kitchen and stop at the stove.",
        "Walk through the hallway past the bathroom and enter the kitchen. Wait near the refrigerator.",
        "Leave the bedroom, follow the long hallway and stop in the kitchen next to the microwave."]),
    (103, "hall_1", "dining_1", [
        "Walk into the living room past the couch and continue to the dining room. Stop at the dining table.",
        "Enter the living room, walk past the television and stop in the dining room by the chandelier.",
        "Go through the living room and into the dining room, stop next to the chairs."]),
    (104, "kitchen_2", "office_1", [
        "Leave the kitchen, walk to the stairs and go up. At the top turn left into the office and stop at the desk.",
        "Walk out of the kitchen and climb the staircase. Enter the office and wait by the bookshelf.",
        "Exit the kitchen, go up the stairs to the landing and stop in the office near the computer."]),
    (105, "living_2", "bed_1", [
        "Walk out of the living room into the hallway, turn left and enter the bedroom. Stop next to the bed.",
        "Leave the living room past the armchair, go into the hallway and stop in the bedroom by the lamp.",
        "Go from the living room to the hallway and into the bedroom, wait at the dresser."]),
]
# REVERIE: (path_id, start, goal, target object at the goal, instructions); path 201 twice, for two
# objects, as REVERIE's paths repeat.
REVERIE_EPISODES = [
    (201, "bed_1", "bath_1", "sink", ["Go to the bathroom and clean the sink", "Go to the bathroom and wipe the sink"]),
    (201, "bed_1", "bath_1", "mirror", ["Go to the bathroom and polish the mirror"]),
    (202, "hall_1", "kitchen_2", "stove", ["Go to the kitchen and turn off the stove"]),
    (203, "kitchen_2", "office_1", "desk", ["Go upstairs to the office and dust the desk",
                                           "Go to the office on level 2 and tidy the desk"]),
]
TRAIN_PATHS = [(1, "bed_1", "kitchen_2"), (2, "bath_1", "living_3"), (3, "office_1", "dining_1"),
               (4, "living_2", "stairs_2"), (5, "kitchen_1", "bed_2")]


def position(vp):
    return VIEWPOINTS[vp][1:]


def neighbours(vp):
    return sorted([b for a, b in EDGES if a == vp] + [a for a, b in EDGES if b == vp])


def shortest_path(start, goal):
    queue, best, parent = [(0.0, start)], {start: 0.0}, {start: None}
    while queue:
        d, u = heapq.heappop(queue)
        if u == goal:
            break
        if d > best[u]:
            continue
        for v in neighbours(u):
            nd = d + math.dist(position(u), position(v))
            if nd < best.get(v, math.inf):
                best[v], parent[v] = nd, u
                heapq.heappush(queue, (nd, v))
    path, node = [], goal
    while node is not None:
        path.append(node)
        node = parent[node]
    return path[::-1], best[goal]


def sector_of(vp, other):
    (x0, y0, _), (x1, y1, _) = position(vp), position(other)
    heading = math.degrees(math.atan2(x1 - x0, y1 - y0)) % 360  # R2R: heading 0 faces +y
    return int(heading // 45)


def captions(vp):
    room = VIEWPOINTS[vp][0]
    things = FURNITURE[room]
    sectors = []
    glimpses = {sector_of(vp, n): VIEWPOINTS[n][0] for n in neighbours(vp) if VIEWPOINTS[n][0] != room}
    for s in range(8):
        a, b = things[s % 4], things[(s + 1) % 4]
        if s in glimpses:
            middle = f"a doorway leading to a {glimpses[s]} with a {FURNITURE[glimpses[s]][0]}"
        else:
            middle = f"a {room} with a {a} and a {b}"
        sectors.append(f"heading {45 * s} - {45 * (s + 1)}:\ndown: a {a} on a wooden floor\n"
                       f"middle: {middle}\ntop: a white ceiling with a light")
    return "\n".join(sectors) + "\n"


def objects(vp, first_id):
    room = VIEWPOINTS[vp][0]
    out = []
    for k, name in enumerate(FURNITURE[room]):
        step = (3 * k + len(vp)) % 12
        out.append({"id": first_id + k, "name": name, "views": [12 + step, 12 + (step + 1) % 12]})
    return out


def pose(vp):
    x, y, z = position(vp)
    return [1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1]


def main(out_dir):
    ids = list(VIEWPOINTS)
    connectivity = []
    for vp in ids:
        near = set(neighbours(vp))
        connectivity.append({"image_id": vp, "pose": pose(vp), "included": True,
                             "visible": [o in near for o in ids], "unobstructed": [o in near for o in ids],
                             "height": 1.5})
    write(out_dir, f"mp3d/connectivity/{SCAN}_connectivity.json", connectivity)
    write(out_dir, "mp3d/connectivity/scans.txt", None, text=SCAN + "\n")
    write(out_dir, f"observations/captions/{SCAN}.json", {vp: captions(vp) for vp in ids})
    write(out_dir, f"observations/objects/{SCAN}.json", {vp: objects(vp, 10 * i) for i, vp in enumerate(ids)})

    def r2r(path_id, start, goal, instructions):
        path, distance = shortest_path(start, goal)
        return {"distance": round(distance, 2), "scan": SCAN, "path_id": path_id, "path": path,
                "heading": 1.5708, "instructions": instructions}

    write(out_dir, "r2r/R2R_val_seen.json", [r2r(*e) for e in EPISODES])
    write(out_dir, "r2r/R2R_train.json", [r2r(p, s, g, ["Walk from here to there."]) for p, s, g in TRAIN_PATHS])

    def reverie(path_id, start, goal, target, instructions):
        entry = r2r(path_id, start, goal, instructions)
        obj = 10 * ids.index(goal) + FURNITURE[VIEWPOINTS[goal][0]].index(target)  # objects(): ids 10 * i + k
        return {"id": f"{path_id}_{obj}", "objId": obj, **entry}

    write(out_dir, "reverie/REVERIE_val_seen.json", [reverie(*e) for e in REVERIE_EPISODES])


def write(out_dir, relative, doc, text=None):
    path = os.path.join(out_dir, relative)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text if text is not None else json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "data/demo")
