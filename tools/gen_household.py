#!/usr/bin/env python3
"""Generate goma's built-in household apartments and scenarios (WAH episode JSON format).

Everything here is authored for goma (own furniture lists, ids, coordinates and prefab
names); only the file format and the typical class vocabulary follow VirtualHome /
Watch-And-Help. Deterministic: the same SEED always gives byte-identical files.

    python3 tools/gen_household.py            # writes crates/goma-envs/data/household/
    python3 tools/gen_household.py --out DIR  # writes DIR/apartments/apt_*.json, DIR/scenarios.json
"""
import argparse
import json
import os
import random
from collections import Counter

SEED = 20250611
ROOMS = ["kitchen", "livingroom", "bedroom", "bathroom"]
FOODS = ["apple", "salmon", "pudding", "cupcake"]
DISHES = ["plate", "cutleryfork", "wineglass", "waterglass"]
TASKS = ["setup_table", "put_fridge", "prepare_food", "put_dishwasher"]
OPENABLE = ["CAN_OPEN", "CONTAINERS"]

# class: (category, prefab stem, size (x, y, z), properties, states, mount)
# mount: "floor" (free-standing) | "edge" (floor, against a wall) | "wall" (hung on a wall at 1.45 m)
#        | "counter" (stands ON the first kitchencounter)
FURN = {
    "kitchentable": ("Furniture", "KitchenTable", (1.8, 0.78, 0.95), ["SURFACES", "MOVABLE"], [], "floor"),
    "kitchencounter": ("Furniture", "KitchenCounter", (2.4, 0.92, 0.65), ["SURFACES"], [], "edge"),
    "kitchencabinet": ("Furniture", "KitchenCabinet", (0.7, 0.7, 0.38), ["SURFACES"] + OPENABLE, ["CLOSED"], "wall"),
    "fridge": ("Appliances", "Fridge", (0.8, 1.9, 0.72), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED"], "edge"),
    "dishwasher": ("Appliances", "Dishwasher", (0.6, 0.85, 0.6), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS"], ["CLOSED", "OFF"], "edge"),
    "stove": ("Appliances", "Stove", (0.9, 0.92, 0.7), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "SURFACES"], ["CLOSED", "OFF"], "edge"),
    "microwave": ("Appliances", "Microwave", (0.52, 0.3, 0.38), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED", "OFF"], "counter"),
    "toaster": ("Appliances", "Toaster", (0.28, 0.2, 0.22), ["HAS_SWITCH", "HAS_PLUG", "MOVABLE"], ["OFF"], "counter"),
    "coffeemaker": ("Appliances", "CoffeeMaker", (0.3, 0.36, 0.25), ["RECIPIENT", "HAS_SWITCH", "HAS_PLUG"], ["OFF"], "counter"),
    "garbagecan": ("Furniture", "TrashBin", (0.35, 0.45, 0.35), ["CAN_OPEN", "CONTAINERS", "MOVABLE"], ["CLOSED"], "edge"),
    "chair": ("Furniture", "Chair", (0.48, 0.92, 0.5), ["SURFACES", "SITTABLE", "MOVABLE"], [], "floor"),
    "coffeetable": ("Furniture", "CoffeeTable", (1.2, 0.44, 0.7), ["SURFACES", "MOVABLE"], [], "floor"),
    "sofa": ("Furniture", "Sofa", (2.2, 0.86, 0.95), ["SURFACES", "SITTABLE", "LIEABLE", "MOVABLE"], [], "floor"),
    "armchair": ("Furniture", "Armchair", (0.9, 0.9, 0.9), ["SURFACES", "SITTABLE", "MOVABLE"], [], "floor"),
    "cabinet": ("Furniture", "Cabinet", (0.9, 1.0, 0.45), ["SURFACES"] + OPENABLE, ["CLOSED"], "edge"),
    "tvstand": ("Furniture", "TVStand", (1.7, 0.5, 0.48), ["SURFACES", "MOVABLE"], [], "edge"),
    "bookshelf": ("Furniture", "Bookshelf", (1.2, 2.0, 0.34), ["SURFACES", "CONTAINERS"], [], "edge"),
    "bed": ("Furniture", "Bed", (2.05, 0.6, 1.6), ["SURFACES", "SITTABLE", "LIEABLE"], [], "edge"),
    "nightstand": ("Furniture", "Nightstand", (0.5, 0.55, 0.45), OPENABLE + ["SURFACES"], ["CLOSED"], "edge"),
    "closet": ("Furniture", "Wardrobe", (1.4, 2.2, 0.6), list(OPENABLE), ["CLOSED"], "edge"),
    "desk": ("Furniture", "Desk", (1.3, 0.75, 0.7), ["SURFACES"] + OPENABLE, ["CLOSED"], "edge"),
    "bathroomcabinet": ("Furniture", "MirrorCabinet", (0.8, 0.7, 0.22), list(OPENABLE), ["CLOSED"], "wall"),
    "bathroomcounter": ("Furniture", "Vanity", (1.3, 0.85, 0.55), ["SURFACES"], [], "edge"),
    "toilet": ("Furniture", "Toilet", (0.42, 0.75, 0.68), OPENABLE + ["SITTABLE"], ["CLOSED"], "edge"),
    "bathtub": ("Furniture", "Bathtub", (1.7, 0.58, 0.78), ["SITTABLE", "LIEABLE"], [], "edge"),
    "towelrack": ("Furniture", "TowelRail", (0.6, 0.05, 0.1), ["SURFACES"], [], "wall"),
    "washingmachine": ("Appliances", "WashingMachine", (0.6, 0.85, 0.6), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED", "OFF"], "edge"),
}

# room: list of (class, min count, max count)
ROOM_FURN = {
    "kitchen": [("kitchentable", 1, 1), ("kitchencounter", 1, 2), ("kitchencabinet", 3, 8), ("fridge", 1, 1),
                ("dishwasher", 1, 1), ("stove", 1, 1), ("microwave", 1, 1), ("chair", 2, 4), ("garbagecan", 0, 1),
                ("toaster", 0, 1), ("coffeemaker", 0, 1)],
    "livingroom": [("coffeetable", 1, 1), ("sofa", 1, 1), ("cabinet", 1, 2), ("tvstand", 1, 1), ("bookshelf", 1, 1),
                   ("armchair", 0, 2)],
    "bedroom": [("bed", 1, 1), ("nightstand", 1, 2), ("closet", 1, 1), ("desk", 1, 1), ("chair", 1, 1),
                ("coffeetable", 0, 1), ("bookshelf", 0, 1)],
    "bathroom": [("bathroomcabinet", 1, 1), ("bathroomcounter", 1, 1), ("toilet", 1, 1), ("bathtub", 0, 1),
                 ("towelrack", 0, 1), ("washingmachine", 0, 1)],
}

G = ["GRABBABLE", "MOVABLE"]
# class: (category, prefab stem, size, properties, states, [(host class, relation, weight), ...])
DISH_HOSTS = [("kitchencabinet", "INSIDE", 8), ("kitchencounter", "ON", 3), ("cabinet", "INSIDE", 2),
              ("tvstand", "ON", 1), ("desk", "ON", 1), ("nightstand", "ON", 1), ("coffeetable", "ON", 1)]
FOOD_HOSTS = [("kitchencabinet", "INSIDE", 5), ("microwave", "INSIDE", 2), ("stove", "INSIDE", 1),
              ("kitchencounter", "ON", 3), ("cabinet", "INSIDE", 2), ("sofa", "ON", 1), ("tvstand", "ON", 1),
              ("nightstand", "INSIDE", 1), ("desk", "ON", 1), ("coffeetable", "ON", 1)]
OBJ = {
    "plate": ("Props", "Plate", (0.27, 0.02, 0.27), ["SURFACES", "GRABBABLE", "RECIPIENT", "MOVABLE"], [], DISH_HOSTS),
    "cutleryfork": ("Props", "Fork", (0.2, 0.02, 0.03), G, [], DISH_HOSTS),
    "wineglass": ("Props", "WineGlass", (0.08, 0.19, 0.08), ["GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE"], [], DISH_HOSTS),
    "waterglass": ("Props", "Tumbler", (0.08, 0.12, 0.08), ["GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE"], [], DISH_HOSTS),
    "apple": ("Food", "Apple", (0.09, 0.09, 0.09), G + ["EATABLE"], [], FOOD_HOSTS),
    "salmon": ("Food", "SalmonFillet", (0.25, 0.05, 0.15), G + ["EATABLE"], [], FOOD_HOSTS),
    "pudding": ("Food", "PuddingCup", (0.1, 0.07, 0.1), G + ["EATABLE"], [], FOOD_HOSTS),
    "cupcake": ("Food", "Cupcake", (0.1, 0.11, 0.1), G + ["EATABLE"], [], FOOD_HOSTS),
    # distractors
    "chips": ("Food", "ChipsBag", (0.25, 0.35, 0.1), G + ["EATABLE"], [], [("kitchencabinet", "INSIDE", 3), ("coffeetable", "ON", 2), ("sofa", "ON", 1)]),
    "milk": ("Food", "MilkCarton", (0.09, 0.25, 0.09), G + ["POURABLE", "DRINKABLE"], [], [("fridge", "INSIDE", 4), ("kitchentable", "ON", 1)]),
    "bananas": ("Food", "Bananas", (0.25, 0.09, 0.18), G + ["EATABLE"], [], [("kitchencounter", "ON", 2), ("kitchentable", "ON", 2), ("fridge", "INSIDE", 1)]),
    "cereal": ("Food", "CerealBox", (0.22, 0.3, 0.08), G + ["EATABLE"], [], [("kitchencabinet", "INSIDE", 4), ("kitchencounter", "ON", 1)]),
    "book": ("Props", "Book", (0.22, 0.04, 0.3), G + ["CAN_OPEN", "READABLE", "HAS_PAPER"], ["CLOSED"], [("bookshelf", "ON", 4), ("nightstand", "ON", 2), ("desk", "ON", 2), ("coffeetable", "ON", 1), ("bed", "ON", 1)]),
    "remotecontrol": ("Props", "Remote", (0.05, 0.03, 0.2), G + ["HAS_SWITCH"], ["OFF"], [("coffeetable", "ON", 3), ("sofa", "ON", 2), ("tvstand", "ON", 2)]),
    "cellphone": ("Props", "Phone", (0.07, 0.01, 0.15), G + ["HAS_SWITCH", "HAS_PLUG"], ["OFF"], [("nightstand", "ON", 3), ("desk", "ON", 2), ("bed", "ON", 1), ("kitchentable", "ON", 1)]),
    "candle": ("Props", "Candle", (0.1, 0.14, 0.1), G + ["HAS_SWITCH"], ["OFF"], [("coffeetable", "ON", 2), ("tvstand", "ON", 1), ("nightstand", "ON", 1), ("bathroomcounter", "ON", 1)]),
    "toothbrush": ("Props", "Toothbrush", (0.02, 0.2, 0.03), G + ["RECIPIENT"], [], [("bathroomcounter", "ON", 3), ("bathroomcabinet", "INSIDE", 2)]),
    "toothpaste": ("Props", "Toothpaste", (0.05, 0.04, 0.18), G + ["POURABLE", "CAN_OPEN", "CREAM"], ["CLOSED"], [("bathroomcabinet", "INSIDE", 3), ("bathroomcounter", "ON", 2)]),
    "barsoap": ("Props", "SoapBar", (0.09, 0.04, 0.06), G + ["CREAM"], [], [("bathroomcounter", "ON", 3), ("bathroomcabinet", "INSIDE", 1)]),
    "towel": ("Props", "Towel", (0.4, 0.08, 0.3), G + ["COVER_OBJECT"], [], [("bathroomcabinet", "INSIDE", 2), ("towelrack", "ON", 3), ("closet", "INSIDE", 2)]),
    "clothesshirt": ("Props", "Shirt", (0.5, 0.05, 0.7), G + ["HANGABLE", "CLOTHES"], [], [("closet", "INSIDE", 4), ("bed", "ON", 1)]),
    "mug": ("Props", "Mug", (0.12, 0.1, 0.09), G + ["RECIPIENT", "POURABLE"], [], [("kitchencabinet", "INSIDE", 3), ("desk", "ON", 2), ("kitchentable", "ON", 1), ("dishwasher", "INSIDE", 1)]),
    "dishbowl": ("Props", "Bowl", (0.2, 0.08, 0.2), G + ["RECIPIENT"], [], [("kitchencabinet", "INSIDE", 3), ("dishwasher", "INSIDE", 2), ("kitchencounter", "ON", 1)]),
    "cutleryknife": ("Props", "Knife", (0.22, 0.02, 0.03), G, [], [("kitchencabinet", "INSIDE", 3), ("kitchencounter", "ON", 2), ("dishwasher", "INSIDE", 1)]),
}
GOAL_CLASSES = DISHES + FOODS
DISTRACTORS = [c for c in OBJ if c not in GOAL_CLASSES]

# (human name, grid cells of the 4 rooms (col, row), number of extra doors beyond a spanning tree)
LAYOUTS = [
    ("Square flat", [(0, 0), (1, 0), (0, 1), (1, 1)], 0),
    ("Railroad flat", [(0, 0), (1, 0), (2, 0), (3, 0)], 0),
    ("L-shaped flat", [(0, 0), (1, 0), (2, 0), (0, 1)], 0),
    ("T-shaped flat", [(0, 0), (1, 0), (2, 0), (1, 1)], 0),
    ("Loop flat", [(0, 0), (1, 0), (0, 1), (1, 1)], 1),
]


def r3(v):
    return round(v, 3) + 0.0


class Apartment:
    def __init__(self, env_id):
        self.rng = random.Random(SEED * 10 + env_id)
        self.env_id = env_id
        self.nodes, self.edges, self.next_id = [], [], 10
        self.box = {}  # node id -> (x0, x1, z0, z1, y0, y1)

    def node(self, cat, cls, prefab, pos, size, props, states, y_bottom=None):
        nid, self.next_id = self.next_id, self.next_id + 1
        yb = pos[1] if y_bottom is None else y_bottom
        center = [pos[0], yb + size[1] / 2, pos[2]]
        self.nodes.append({"id": nid, "category": cat, "class_name": cls, "prefab_name": prefab,
                           "obj_transform": {"position": [r3(v) for v in pos], "rotation": [0.0, 0.0, 0.0, 1.0],
                                             "scale": [1.0, 1.0, 1.0]},
                           "bounding_box": {"center": [r3(v) for v in center], "size": [r3(v) for v in size]},
                           "properties": list(props), "states": list(states)})
        self.box[nid] = (pos[0] - size[0] / 2, pos[0] + size[0] / 2, pos[2] - size[2] / 2, pos[2] + size[2] / 2,
                         yb, yb + size[1])
        return nid

    def edge(self, a, rel, b):
        self.edges.append({"from_id": a, "relation_type": rel, "to_id": b})

    def build(self):
        rng = self.rng
        self.name, cells, extra = LAYOUTS[self.env_id]
        ncol, nrow = max(c for c, _ in cells) + 1, max(r for _, r in cells) + 1
        q = lambda lo, hi: rng.randint(lo * 20, hi * 20) / 20  # 5 cm grid keeps shared walls exact
        widths, depths = [q(4.5, 7.5) for _ in range(ncol)], [q(4.5, 7) for _ in range(nrow)]
        ox, oz = q(-12, -2), q(-12, -2)
        order = ROOMS[:]
        rng.shuffle(order)
        self.rooms, grid = {}, {}
        for cls, (c, r) in zip(order, cells):
            x0, z0 = ox + sum(widths[:c]), oz + sum(depths[:r])
            w, d = widths[c], depths[r]
            rid = self.node("Rooms", cls, "GOMA_ROO_%s_%02d" % (cls.capitalize(), rng.randint(1, 5)),
                            [x0 + w / 2, 0.0, z0 + d / 2], (w, 3.0, d), [], [], y_bottom=-0.25)
            self.box[rid] = (x0, x0 + w, z0, z0 + d, 0.0, 3.0)
            self.rooms[cls], grid[(c, r)] = rid, rid
        self.doors(grid, extra)
        self.furnish()
        self.populate()
        return {"env_id": self.env_id, "name": self.name, "init_graph": {"nodes": self.nodes, "edges": self.edges}}

    def doors(self, grid, extra):
        rng = self.rng
        pairs = [(a, b) for a in grid for b in grid if a < b and abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1]
        rng.shuffle(pairs)
        comp = {k: k for k in grid}
        chosen, spare = [], []
        for a, b in pairs:
            if comp[a] != comp[b]:
                old = comp[b]
                comp.update({k: comp[a] for k in comp if comp[k] == old})
                chosen.append((a, b))
            else:
                spare.append((a, b))
        chosen += spare[:extra]
        self.keepout = {rid: [] for rid in grid.values()}  # floor areas kept clear in front of doors
        for a, b in chosen:
            ra, rb = grid[a], grid[b]
            if rng.random() < 0.5:
                ra, rb = rb, ra
            A, B = self.box[ra], self.box[rb]
            if a[1] == b[1]:  # rooms side by side along x: the wall has constant x
                wx = A[1] if abs(A[1] - B[0]) < 1e-6 else A[0]
                z = rng.uniform(max(A[2], B[2]) + 1.0, min(A[3], B[3]) - 1.0)
                pos, size = [wx + (0.05 if wx == A[0] else -0.05), 0.0, z], (0.1, 2.05, 0.9)
            else:  # the wall has constant z
                wz = A[3] if abs(A[3] - B[2]) < 1e-6 else A[2]
                x = rng.uniform(max(A[0], B[0]) + 1.0, min(A[1], B[1]) - 1.0)
                pos, size = [x, 0.0, wz + (0.05 if wz == A[2] else -0.05)], (0.9, 2.05, 0.1)
            did = self.node("Doors", "door", "GOMA_DOO_Door_%02d" % rng.randint(1, 6), pos, size, ["CAN_OPEN"], ["OPEN"])
            self.edge(did, "INSIDE", ra)
            self.edge(did, "BETWEEN", ra)
            self.edge(did, "BETWEEN", rb)
            d = self.box[did]
            for rid in (ra, rb):
                self.keepout[rid].append((d[0] - 0.8, d[1] + 0.8, d[2] - 0.8, d[3] + 0.8))

    def spot(self, room, sz, mount, layer):
        """Free (x, z) for a piece of size sz in room box; returns (pos, size) or (None, sz)."""
        rng = self.rng
        x0, x1, z0, z1 = room[0] + 0.05, room[1] - 0.05, room[2] + 0.05, room[3] - 0.05
        for _ in range(500):
            s = sz
            if mount == "floor":
                px, pz = rng.uniform(x0 + 0.5 + s[0] / 2, x1 - 0.5 - s[0] / 2), rng.uniform(z0 + 0.5 + s[2] / 2, z1 - 0.5 - s[2] / 2)
            else:  # against one of the four walls; along x-walls the piece is turned (x/z extents swapped)
                side = rng.randrange(4)
                if side >= 2:
                    s = (sz[2], sz[1], sz[0])
                px, pz = rng.uniform(x0 + s[0] / 2, x1 - s[0] / 2), rng.uniform(z0 + s[2] / 2, z1 - s[2] / 2)
                px = [px, px, x0 + s[0] / 2, x1 - s[0] / 2][side]
                pz = [z0 + s[2] / 2, z1 - s[2] / 2, pz, pz][side]
            box = (px - s[0] / 2 - 0.05, px + s[0] / 2 + 0.05, pz - s[2] / 2 - 0.05, pz + s[2] / 2 + 0.05)
            if all(box[1] <= b[0] or b[1] <= box[0] or box[3] <= b[2] or b[3] <= box[2] for b in layer):
                layer.append(box)
                return [px, 1.45 if mount == "wall" else 0.0, pz], s
        return None, sz

    def furnish(self):
        rng = self.rng
        self.furn = []  # (id, class, room class)
        for room in ROOMS:
            rid = self.rooms[room]
            layers = {"floor": list(self.keepout[rid]), "wall": list(self.keepout[rid])}  # keep doorways clear
            counter, slot = None, 0.0
            for cls, lo, hi in ROOM_FURN[room]:
                cat, stem, size, props, states, mount = FURN[cls]
                for _ in range(rng.randint(lo, hi)):
                    sz = tuple(v * rng.uniform(0.92, 1.08) for v in size)
                    prefab = "GOMA_%s_%s_%02d" % ("APP" if cat == "Appliances" else "FUR", stem, rng.randint(1, 9))
                    if mount == "counter":  # appliances stand side by side on the first counter
                        C = self.box[counter]
                        long_x = C[1] - C[0] >= C[3] - C[2]
                        if not long_x:
                            sz = (sz[2], sz[1], sz[0])
                        ext = sz[0] if long_x else sz[2]
                        at = (C[0] if long_x else C[2]) + slot + 0.1 + ext / 2
                        slot += ext + 0.1
                        pos = [at, C[5], (C[2] + C[3]) / 2] if long_x else [(C[0] + C[1]) / 2, C[5], at]
                    else:
                        pos, sz = self.spot(self.box[rid], sz, mount, layers["wall" if mount == "wall" else "floor"])
                        if pos is None:
                            continue  # room is full: skip this piece
                    fid = self.node(cat, cls, prefab, pos, sz, props, states)
                    self.edge(fid, "INSIDE", rid)
                    if mount == "counter":
                        self.edge(fid, "ON", counter)
                    if cls == "kitchencounter" and counter is None:
                        counter = fid
                    self.furn.append((fid, cls, room))
        first = lambda c, r: next(f for f, cl, rm in self.furn if cl == c and rm == r)
        self.kitchentable, self.coffeetable = first("kitchentable", "kitchen"), first("coffeetable", "livingroom")
        self.fridge, self.dishwasher = first("fridge", "kitchen"), first("dishwasher", "kitchen")

    def populate(self):
        rng = self.rng
        targets = {self.kitchentable, self.coffeetable, self.fridge, self.dishwasher}
        self.objects = {}  # class -> [ids]
        plan = [(c, rng.randint(3, 6)) for c in GOAL_CLASSES]
        extra = rng.sample(DISTRACTORS, rng.randint(10, 15))
        counts = [1] * len(extra)
        for _ in range(rng.randint(15, 25) - len(extra)):
            counts[rng.randrange(len(extra))] += 1
        plan += list(zip(extra, counts))
        for cls, n in plan:
            cat, stem, size, props, states, hosts = OBJ[cls]
            ok = [(fid, fc) for fid, fc, _ in self.furn if not (cls in GOAL_CLASSES and fid in targets)]
            per = Counter(fc for _, fc in ok)  # a host class's weight is shared by its instances
            cands = [(fid, rel, w / per[fc]) for fid, fc in ok for hc, rel, w in hosts if fc == hc]
            picks = rng.choices(cands, weights=[w for _, _, w in cands], k=n)
            while n > 1 and len({p[0] for p in picks}) == 1:  # spread over >= 2 locations
                picks = rng.choices(cands, weights=[w for _, _, w in cands], k=n)
            for fid, rel, _ in picks:
                H = self.box[fid]
                mx, mz = max(0.0, (H[1] - H[0] - size[0]) / 2 * 0.9), max(0.0, (H[3] - H[2] - size[2]) / 2 * 0.9)
                cx, cz = (H[0] + H[1]) / 2, (H[2] + H[3]) / 2
                y = H[5] if rel == "ON" else H[4] + 0.05
                pos = [cx + rng.uniform(-mx, mx), y, cz + rng.uniform(-mz, mz)]
                oid = self.node(cat, cls, "GOMA_PRO_%s_%02d" % (stem, rng.randint(1, 4)), pos, size, props, states)
                self.edge(oid, rel, fid)
                self.edge(oid, "INSIDE", self.rooms[next(rm for f, _, rm in self.furn if f == fid)])
                self.objects.setdefault(cls, []).append(oid)


def make_goal(rng, apt, task):
    table = rng.choice([apt.kitchentable, apt.coffeetable])
    glass = rng.choice(["wineglass", "waterglass"])
    if task == "setup_table":
        n = rng.randint(1, 3)
        return {"on_%s_%d" % (c, table): n for c in ["plate", "cutleryfork", glass]}
    pool, fmt, tgt = {"put_fridge": (FOODS, "inside", apt.fridge), "prepare_food": (FOODS, "on", table),
                      "put_dishwasher": (["plate", "cutleryfork", glass], "inside", apt.dishwasher)}[task]
    while True:
        classes = rng.sample(pool, rng.randint(2, 3))
        goal = {"%s_%s_%d" % (fmt, c, tgt): min(rng.randint(1, 3), len(apt.objects[c])) for c in classes}
        if 3 <= sum(goal.values()) <= 9:
            return goal


def dump(path, obj):
    with open(path, "w") as f:
        f.write(json.dumps(obj, indent=1) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "crates", "goma-envs", "data", "household"))
    out = ap.parse_args().out
    os.makedirs(os.path.join(out, "apartments"), exist_ok=True)
    srng = random.Random(SEED)
    scenarios = []
    for k in range(len(LAYOUTS)):
        apt = Apartment(k)
        dump(os.path.join(out, "apartments", "apt_%d.json" % k), apt.build())
        previous = []
        for task in TASKS + [TASKS[k % len(TASKS)]]:  # 4 goal types + one extra variant (rotating type)
            goal = make_goal(srng, apt, task)
            while goal in previous:
                goal = make_goal(srng, apt, task)
            previous.append(goal)
            scenarios.append({"task_id": len(scenarios), "task_name": task, "env_id": k,
                              "init_rooms": srng.sample(ROOMS, 2), "task_goal": {"0": goal, "1": {}}})
    dump(os.path.join(out, "scenarios.json"), scenarios)


if __name__ == "__main__":
    main()
