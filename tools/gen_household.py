#!/usr/bin/env python3
"""Generate goma's built-in household apartments and scenarios (WAH episode JSON format).

Everything here is authored for goma (own furniture lists, ids, coordinates and prefab
names); only the file format and the typical class vocabulary follow VirtualHome /
Watch-And-Help. Deterministic: the same SEED always gives byte-identical files.

The numbers the generator draws from (furniture per room, goal-class objects per class, where
they lie, distractors, goal shapes) are set to the statistics of the real VirtualHome episodes as
measured by tools/household_stats.py: no node, id, coordinate or prefab name of them is used.
Each apartment's objects are placed first; each scenario's goal is then drawn from the goal
prior restricted to the goals that apartment can satisfy.

    python3 tools/gen_household.py            # writes crates/goma-envs/data/household/
    python3 tools/gen_household.py --out DIR  # writes DIR/apartments/apt_*.json, DIR/scenarios.json
"""
import argparse
import itertools
import json
import os
import random
from collections import Counter

SEED = 20250611
ROOMS = ["kitchen", "livingroom", "bedroom", "bathroom"]
FOODS = ["apple", "salmon", "pudding", "cupcake"]
DISHES = ["plate", "cutleryfork", "wineglass", "waterglass"]
GOAL_CLASSES = DISHES + FOODS
TASKS = ["setup_table", "put_fridge", "prepare_food", "put_dishwasher"]
OPENABLE = ["CAN_OPEN", "CONTAINERS"]

# class: (category, prefab stem, size (x, y, z), properties, states, mount)
# mount: "floor" (free-standing) | "edge" (floor, against a wall) | "wall" (hung on a wall at 1.45 m)
#        | "counter" (stands ON the room's first kitchencounter) | "desk" (stands ON a desk of the room)
FURN = {
    "kitchentable": ("Furniture", "KitchenTable", (1.8, 0.78, 0.95), ["SURFACES", "MOVABLE"], [], "floor"),
    "kitchencounter": ("Furniture", "KitchenCounter", (2.4, 0.92, 0.65), ["SURFACES"], [], "edge"),
    "kitchencabinet": ("Furniture", "KitchenCabinet", (0.7, 0.7, 0.38), ["SURFACES"] + OPENABLE, ["CLOSED"], "wall"),
    "fridge": ("Appliances", "Fridge", (0.8, 1.9, 0.72), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED"], "edge"),
    "dishwasher": ("Appliances", "Dishwasher", (0.6, 0.85, 0.6), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS"], ["CLOSED", "OFF"], "edge"),
    "stove": ("Appliances", "Stove", (0.9, 0.92, 0.7), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "SURFACES"], ["CLOSED", "OFF"], "edge"),
    "sink": ("Furniture", "SinkUnit", (0.8, 0.88, 0.6), ["CONTAINERS", "RECIPIENT"], [], "edge"),
    "microwave": ("Appliances", "Microwave", (0.52, 0.3, 0.38), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED", "OFF"], "counter"),
    "toaster": ("Appliances", "Toaster", (0.28, 0.2, 0.22), ["CONTAINERS", "HAS_SWITCH", "HAS_PLUG", "MOVABLE"], ["OFF"], "counter"),
    "coffeemaker": ("Appliances", "CoffeeMaker", (0.3, 0.36, 0.25), OPENABLE + ["RECIPIENT", "HAS_SWITCH", "HAS_PLUG"], ["CLOSED", "OFF"], "counter"),
    "garbagecan": ("Furniture", "TrashBin", (0.35, 0.45, 0.35), OPENABLE + ["MOVABLE"], ["CLOSED"], "edge"),
    "bench": ("Furniture", "Bench", (1.4, 0.45, 0.4), ["SURFACES", "SITTABLE", "LIEABLE", "MOVABLE"], [], "floor"),
    "coffeetable": ("Furniture", "CoffeeTable", (1.2, 0.44, 0.7), ["SURFACES", "MOVABLE"], [], "floor"),
    "sofa": ("Furniture", "Sofa", (2.2, 0.86, 0.95), ["SURFACES", "SITTABLE", "LIEABLE", "MOVABLE"], [], "floor"),
    "cabinet": ("Furniture", "Cabinet", (0.9, 1.0, 0.45), ["SURFACES"] + OPENABLE, ["CLOSED"], "edge"),
    "tvstand": ("Furniture", "TVStand", (1.7, 0.5, 0.48), ["SURFACES", "MOVABLE"], [], "edge"),
    "bookshelf": ("Furniture", "Bookshelf", (1.2, 2.0, 0.34), ["SURFACES", "CONTAINERS"], [], "edge"),
    "bed": ("Furniture", "Bed", (2.05, 0.6, 1.6), ["SURFACES", "SITTABLE", "LIEABLE"], [], "edge"),
    "nightstand": ("Furniture", "Nightstand", (0.5, 0.55, 0.45), OPENABLE + ["SURFACES"], ["CLOSED"], "edge"),
    "closet": ("Furniture", "Wardrobe", (1.4, 2.2, 0.6), list(OPENABLE), ["CLOSED"], "edge"),
    "desk": ("Furniture", "Desk", (1.3, 0.75, 0.7), ["SURFACES", "MOVABLE"], [], "edge"),
    "mousemat": ("Electronics", "MousePad", (0.26, 0.01, 0.22), ["SURFACES", "MOVABLE"], [], "desk"),
    "bathroomcabinet": ("Furniture", "MirrorCabinet", (0.8, 0.7, 0.22), list(OPENABLE), ["CLOSED"], "wall"),
    "bathroomcounter": ("Furniture", "Vanity", (1.3, 0.85, 0.55), ["SURFACES"], [], "edge"),
    "toilet": ("Furniture", "Toilet", (0.42, 0.75, 0.68), OPENABLE + ["SITTABLE"], ["CLOSED"], "edge"),
    "bathtub": ("Furniture", "Bathtub", (1.7, 0.58, 0.78), ["SITTABLE", "LIEABLE"], [], "edge"),
    "washingmachine": ("Appliances", "WashingMachine", (0.6, 0.85, 0.6), ["CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"], ["CLOSED", "OFF"], "edge"),
}

# room: [(class, counts to draw from uniformly)], placed in this order (required pieces first).
# Every apartment also gets exactly one "cabinet", in its living room or a bedroom.
ROOM_FURN = {
    "kitchen": [("kitchencounter", [1]), ("fridge", [1]), ("dishwasher", [1]), ("stove", [1]), ("kitchentable", [1, 1, 1, 1, 2]),
                ("sink", [1, 1, 1, 2]), ("kitchencounter", [0, 1, 2, 2]), ("microwave", [1]), ("coffeemaker", [1]), ("toaster", [1]),
                ("kitchencabinet", [2, 3, 4, 5, 6, 7, 8]), ("bench", [0, 2, 2, 2, 4]), ("tvstand", [0, 1, 1, 1, 1]),
                ("bookshelf", [0, 1, 1, 2]), ("garbagecan", [0, 0, 1])],
    "livingroom": [("coffeetable", [1]), ("sofa", [1]), ("cabinet", []), ("tvstand", [0, 1, 1, 1]), ("desk", [0, 1, 1, 1]),
                   ("mousemat", [0, 1, 1]), ("closet", [0, 1, 1, 1]), ("nightstand", [0, 0, 0, 1]),
                   ("bookshelf", [0, 1, 1, 2])],
    "bedroom": [("bed", [1]), ("nightstand", [1, 1, 2]), ("closet", [1, 1, 2]), ("cabinet", []), ("desk", [0, 1, 1, 1]),
                ("mousemat", [0, 1, 1]), ("coffeetable", [0, 1]), ("sofa", [0, 1]), ("bookshelf", [0, 1, 1]),
                ("garbagecan", [0, 0, 0, 1])],
    "bathroom": [("bathroomcounter", [1]), ("toilet", [1]), ("washingmachine", [1]), ("bathroomcabinet", [1]),
                 ("sink", [0, 1, 1, 1, 1]), ("closet", [0, 0, 0, 1]), ("bathtub", [0, 1])],
}

# Fixtures: lamps, switches, windows and such (never a place, never grabbable).
# class: (category, prefab stem, size, properties, states, mount, counts per room)
# mount: "ceiling" | "wall" (at height FIX_HEIGHT) | "floor" (against a wall) | "on <class>" / "above <class>"
# (one per piece of that class in the room, with the given probability instead of counts) | "in <class>"
# (drawers: the given counts per piece of that class)
FIX_HEIGHT = {"walllamp": 1.9, "lightswitch": 1.15, "powersocket": 0.3, "window": 0.9, "curtains": 0.8,
              "wallshelf": 1.5, "photoframe": 1.4}
FIXTURES = {
    "ceilinglamp": ("Lamps", "CeilingLight", (0.5, 0.18, 0.5), [], [], "ceiling", [1, 1, 2]),
    "walllamp": ("Lamps", "WallLight", (0.25, 0.3, 0.15), ["HAS_SWITCH"], ["OFF"], "wall", [0, 1, 2, 3]),
    "lightswitch": ("Electronics", "LightSwitch", (0.08, 0.12, 0.03), ["HAS_SWITCH"], ["ON"], "wall", [1, 1, 2]),
    "powersocket": ("Electronics", "Socket", (0.08, 0.08, 0.03), [], [], "wall", [1, 2, 3]),
    "window": ("Windows", "Window", (1.2, 1.3, 0.1), ["CAN_OPEN"], ["CLOSED"], "wall", [0, 1, 1, 2]),
    "curtains": ("Decor", "Curtain", (0.7, 1.6, 0.06), ["CAN_OPEN", "COVER_OBJECT", "MOVABLE"], ["OPEN"], "wall", [0, 1, 2]),
    "wallshelf": ("Furniture", "WallShelf", (0.8, 0.04, 0.22), [], [], "wall", [0, 0, 1]),
    "photoframe": ("Decor", "PhotoFrame", (0.3, 0.4, 0.03), [], [], "wall", [0, 1, 2]),
    "plant": ("Decor", "PottedPlant", (0.35, 0.6, 0.35), [], [], "floor", [0, 1, 1, 2]),
    "tv": ("Electronics", "Television", (1.1, 0.65, 0.1), ["HAS_PLUG", "HAS_SWITCH", "LOOKABLE"], ["OFF"], "on tvstand", 1.0),
    "computer": ("Electronics", "Computer", (0.2, 0.45, 0.45), ["HAS_SWITCH", "LOOKABLE"], ["OFF"], "on desk", 0.5),
    "cpuscreen": ("Electronics", "Monitor", (0.55, 0.4, 0.18), [], [], "on desk", 0.5),
    "tablelamp": ("Lamps", "TableLamp", (0.25, 0.45, 0.25), ["HAS_PLUG", "HAS_SWITCH"], ["OFF"], "on nightstand", 0.6),
    "faucet": ("Furniture", "Tap", (0.06, 0.25, 0.2), ["HAS_SWITCH"], ["OFF"], "on sink", 1.0),
    "stovefan": ("Appliances", "CookerHood", (0.9, 0.4, 0.5), [], [], "above stove", 1.0),
    "closetdrawer": ("Furniture", "WardrobeDrawer", (0.6, 0.2, 0.5), [], [], "in closet", [2, 3, 4]),
    "kitchencounterdrawer": ("Furniture", "CounterDrawer", (0.5, 0.15, 0.5), [], [], "in kitchencounter", [1, 2, 3]),
}

G = ["GRABBABLE", "MOVABLE"]
# Goal-class objects: class: (category, prefab stem, size, properties, states)
GOAL_OBJ = {
    "plate": ("Props", "Plate", (0.27, 0.02, 0.27), ["SURFACES", "GRABBABLE", "RECIPIENT", "MOVABLE"], []),
    "cutleryfork": ("Props", "Fork", (0.2, 0.02, 0.03), G, []),
    "wineglass": ("Props", "WineGlass", (0.08, 0.19, 0.08), ["GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE"], []),
    "waterglass": ("Props", "Tumbler", (0.08, 0.12, 0.08), ["GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE"], []),
    "apple": ("Food", "Apple", (0.09, 0.09, 0.09), G + ["EATABLE"], []),
    "salmon": ("Food", "SalmonFillet", (0.25, 0.05, 0.15), G + ["EATABLE"], []),
    "pudding": ("Food", "PuddingCup", (0.1, 0.07, 0.1), G + ["EATABLE"], []),
    "cupcake": ("Food", "Cupcake", (0.1, 0.11, 0.1), G + ["EATABLE"], []),
}
# How many objects a goal class has in an apartment: weights of 0, 1, 2, ... objects (the
# distribution of per-class counts in the real episodes, measured by household_stats.py).
CLASS_COUNT_WEIGHTS = [55, 50, 64, 67, 64, 19, 5, 3, 1]
# Where a goal-class object lies: first the kind of place, then a host class by weight (a class's
# weight is shared by its instances). Real apartments hide 52-76% of their goal-class objects in
# closed containers (mean 64-66%), leave about 7% on a room's floor and the rest on surfaces: each
# apartment draws its hidden share from HIDDEN_SHARE and deals the kinds out to its objects. Goal-class objects never start at a goal target
# (the first kitchentable and living-room coffeetable, the fridge and stove for food, the
# dishwasher for dishes) and never in the bathroom.
HIDDEN_SHARE, FLOOR_SHARE = (0.54, 0.78), 0.07
# Objects of a class are often kept together (real apartments: 1.8 distinct places per goal class
# for 2.4 objects): an object joins a place already holding its class, of its kind, this often.
SAME_HOST = 0.5
HOSTS = {
    "dish": {"hidden": [("kitchencabinet", 47), ("cabinet", 38), ("fridge", 7), ("stove", 6), ("microwave", 2)],
             "surface": [("kitchencounter", 4), ("coffeetable", 3), ("kitchentable", 3), ("sofa", 2), ("bench", 2),
                         ("desk", 1), ("tvstand", 1)],
             "floor": [("livingroom", 8), ("bedroom", 1), ("kitchen", 1)]},
    "food": {"hidden": [("kitchencabinet", 29), ("cabinet", 52), ("microwave", 19)],
             "surface": [("kitchencounter", 4), ("coffeetable", 3), ("kitchentable", 3), ("sofa", 2), ("bench", 2),
                         ("desk", 1), ("tvstand", 1)],
             "floor": [("livingroom", 9), ("bedroom", 1)]},
}

# Distractors (grabbable, not of a goal class): class: (category, prefab stem, size, properties, states,
# frequency weight, [(host, relation, weight)]). host "floor:<room>" lies on that room's floor, "wall:<room>"
# hangs on a wall of it (in VirtualHome terms: in the room, on nothing goma models).
CLO = G + ["CLOTHES"]
DISTRACTORS = {
    "hanger": ("Props", "Hanger", (0.42, 0.22, 0.02), G + ["HANGABLE"], [], 13, [("closet", "INSIDE", 1)]),
    "clothespile": ("Props", "LaundryPile", (0.45, 0.25, 0.4), CLO + ["CAN_OPEN", "CONTAINERS"], ["CLOSED"], 13,
                    [("closet", "INSIDE", 3), ("floor:bedroom", "", 3), ("floor:bathroom", "", 2), ("washingmachine", "INSIDE", 1)]),
    "clothespants": ("Props", "Trousers", (0.4, 0.05, 0.6), CLO, [], 7, [("closet", "INSIDE", 5), ("bed", "ON", 1), ("floor:bedroom", "", 1)]),
    "clothesshirt": ("Props", "Shirt", (0.5, 0.05, 0.7), CLO + ["HANGABLE"], [], 5, [("closet", "INSIDE", 4), ("bed", "ON", 1)]),
    "towel": ("Props", "Towel", (0.4, 0.08, 0.3), G + ["COVER_OBJECT"], [], 5,
              [("floor:bathroom", "", 3), ("bathroomcounter", "ON", 1), ("closet", "INSIDE", 1), ("bathroomcabinet", "INSIDE", 1)]),
    "towelrack": ("Props", "TowelRail", (0.6, 0.05, 0.1), G + ["SURFACES"], [], 2.5, [("wall:bathroom", "", 1)]),
    "slippers": ("Props", "Slippers", (0.3, 0.08, 0.28), G + ["CLOTHES"], [], 1.5, [("floor:bedroom", "", 2), ("floor:bathroom", "", 1)]),
    "wallpictureframe": ("Decor", "Painting", (0.6, 0.45, 0.04), G + ["HANGABLE", "HAS_PAPER"], [], 8.5,
                         [("wall:livingroom", "", 3), ("wall:bedroom", "", 2), ("wall:kitchen", "", 2), ("wall:bathroom", "", 1)]),
    "rug": ("Decor", "Rug", (1.6, 0.01, 1.1), G + ["LIEABLE", "SITTABLE", "SURFACES"], [], 5.5,
            [("floor:livingroom", "", 2), ("floor:bedroom", "", 2), ("floor:kitchen", "", 1), ("floor:bathroom", "", 2)]),
    "pillow": ("Decor", "Cushion", (0.45, 0.15, 0.45), G, [], 6.5, [("bed", "ON", 3), ("sofa", "ON", 3)]),
    "chair": ("Furniture", "Chair", (0.48, 0.92, 0.5), G + ["SITTABLE", "SURFACES"], [], 4,
              [("floor:kitchen", "", 3), ("floor:bedroom", "", 1), ("floor:livingroom", "", 1)]),
    "book": ("Props", "Book", (0.22, 0.04, 0.3), G + ["CAN_OPEN", "READABLE", "HAS_PAPER"], ["CLOSED"], 10,
             [("bookshelf", "INSIDE", 6), ("desk", "ON", 1), ("nightstand", "ON", 1), ("coffeetable", "ON", 1), ("bed", "ON", 1)]),
    "folder": ("Props", "Folder", (0.24, 0.03, 0.32), G + ["CAN_OPEN", "CONTAINERS", "READABLE", "HAS_PAPER"], ["CLOSED"], 4,
               [("bookshelf", "INSIDE", 3), ("desk", "ON", 2), ("cabinet", "INSIDE", 1)]),
    "paper": ("Props", "PaperSheet", (0.21, 0.01, 0.3), G + ["READABLE", "HAS_PAPER"], [], 1.2, [("desk", "ON", 2), ("bookshelf", "INSIDE", 1)]),
    "box": ("Props", "Carton", (0.4, 0.3, 0.3), G + ["CAN_OPEN", "CONTAINERS", "COVER_OBJECT", "RECIPIENT"], ["CLOSED"], 2,
            [("closet", "INSIDE", 1), ("bookshelf", "INSIDE", 1), ("floor:bedroom", "", 1), ("floor:livingroom", "", 1)]),
    "candle": ("Props", "Candle", (0.1, 0.14, 0.1), G + ["HAS_SWITCH"], ["OFF"], 1,
               [("coffeetable", "ON", 2), ("tvstand", "ON", 1), ("bathroomcounter", "ON", 1)]),
    "clock": ("Props", "AlarmClock", (0.15, 0.12, 0.08), G + ["HAS_SWITCH"], ["ON"], 0.5, [("nightstand", "ON", 2), ("wall:kitchen", "", 1)]),
    "toy": ("Props", "ToyCar", (0.2, 0.1, 0.12), G, [], 0.5, [("floor:bedroom", "", 1), ("bookshelf", "INSIDE", 1)]),
    "dishbowl": ("Props", "Bowl", (0.2, 0.08, 0.2), G + ["RECIPIENT"], [], 3.5,
                 [("kitchencabinet", "INSIDE", 1), ("kitchencounter", "ON", 1), ("sink", "INSIDE", 2), ("dishwasher", "INSIDE", 1)]),
    "cutleryknife": ("Props", "Knife", (0.22, 0.02, 0.03), G, [], 3,
                     [("kitchencounter", "ON", 2), ("kitchencabinet", "INSIDE", 1), ("sink", "INSIDE", 1), ("kitchentable", "ON", 1)]),
    "condimentbottle": ("Props", "SauceBottle", (0.07, 0.2, 0.07), G + ["POURABLE"], [], 2.5,
                        [("kitchencounter", "ON", 2), ("kitchentable", "ON", 1), ("fridge", "INSIDE", 1)]),
    "condimentshaker": ("Props", "SaltShaker", (0.05, 0.1, 0.05), G, [], 2.5, [("kitchentable", "ON", 2), ("kitchencounter", "ON", 2)]),
    "mug": ("Props", "Mug", (0.12, 0.1, 0.09), G + ["RECIPIENT", "POURABLE"], [], 2,
            [("kitchencabinet", "INSIDE", 1), ("desk", "ON", 1), ("kitchentable", "ON", 1), ("sink", "INSIDE", 1), ("bookshelf", "INSIDE", 1)]),
    "coffeepot": ("Props", "CoffeePot", (0.15, 0.2, 0.15), G + ["RECIPIENT", "POURABLE"], [], 1, [("kitchencounter", "ON", 2), ("coffeemaker", "INSIDE", 1)]),
    "washingsponge": ("Props", "Sponge", (0.1, 0.04, 0.07), G, [], 1, [("sink", "INSIDE", 2), ("kitchencounter", "ON", 1)]),
    "dishwashingliquid": ("Props", "DishSoap", (0.07, 0.22, 0.05), G + ["POURABLE"], [], 1, [("kitchencounter", "ON", 2), ("sink", "INSIDE", 1)]),
    "oventray": ("Props", "BakingTray", (0.45, 0.03, 0.35), G + ["SURFACES", "RECIPIENT"], [], 1, [("stove", "INSIDE", 1)]),
    "fryingpan": ("Props", "Skillet", (0.3, 0.05, 0.45), G + ["RECIPIENT"], [], 0.6, [("stove", "ON", 2), ("kitchencabinet", "INSIDE", 1)]),
    "cookingpot": ("Props", "Saucepan", (0.25, 0.15, 0.35), G + ["RECIPIENT"], [], 0.6, [("stove", "ON", 2), ("kitchencabinet", "INSIDE", 1)]),
    "cuttingboard": ("Props", "ChoppingBoard", (0.4, 0.02, 0.25), G + ["SURFACES"], [], 0.3, [("kitchencounter", "ON", 1)]),
    "chips": ("Food", "ChipsBag", (0.25, 0.35, 0.1), G + ["EATABLE"], [], 2,
              [("kitchencabinet", "INSIDE", 2), ("coffeetable", "ON", 1), ("sofa", "ON", 1), ("kitchencounter", "ON", 1)]),
    "breadslice": ("Food", "BreadSlice", (0.12, 0.02, 0.12), G + ["EATABLE"], [], 2, [("toaster", "INSIDE", 2), ("kitchencounter", "ON", 1)]),
    "bananas": ("Food", "Bananas", (0.25, 0.09, 0.18), G + ["EATABLE"], [], 2, [("kitchencounter", "ON", 2), ("kitchentable", "ON", 2), ("fridge", "INSIDE", 1)]),
    "bellpepper": ("Food", "Pepper", (0.09, 0.1, 0.09), G + ["EATABLE"], [], 1.5, [("fridge", "INSIDE", 2), ("kitchencounter", "ON", 1)]),
    "plum": ("Food", "Plum", (0.05, 0.05, 0.05), G + ["EATABLE"], [], 0.7, [("kitchentable", "ON", 1), ("fridge", "INSIDE", 1)]),
    "pie": ("Food", "Pie", (0.25, 0.06, 0.25), G + ["EATABLE"], [], 0.6, [("fridge", "INSIDE", 1), ("kitchencounter", "ON", 1)]),
    "cereal": ("Food", "CerealBox", (0.22, 0.3, 0.08), G + ["EATABLE"], [], 0.6, [("kitchencabinet", "INSIDE", 4), ("kitchencounter", "ON", 1)]),
    "cutlets": ("Food", "PorkChops", (0.2, 0.03, 0.15), G + ["EATABLE"], [], 0.6, [("fridge", "INSIDE", 1)]),
    "milk": ("Food", "MilkCarton", (0.09, 0.25, 0.09), G + ["POURABLE", "DRINKABLE"], [], 0.6, [("fridge", "INSIDE", 4), ("kitchentable", "ON", 1)]),
    "chocolatesyrup": ("Food", "SyrupBottle", (0.07, 0.2, 0.07), G + ["POURABLE"], [], 0.7, [("kitchencabinet", "INSIDE", 1), ("fridge", "INSIDE", 1)]),
    "whippedcream": ("Food", "CreamCan", (0.07, 0.2, 0.07), G + ["POURABLE"], [], 0.4, [("fridge", "INSIDE", 1)]),
    "juice": ("Food", "JuiceCarton", (0.09, 0.25, 0.09), G + ["POURABLE", "DRINKABLE"], [], 0.3, [("fridge", "INSIDE", 1)]),
    "hairproduct": ("Props", "HairSpray", (0.06, 0.2, 0.06), G + ["CREAM"], [], 2.5,
                    [("bathroomcounter", "ON", 2), ("bathroomcabinet", "INSIDE", 1), ("floor:bathroom", "", 1)]),
    "facecream": ("Props", "FaceCream", (0.07, 0.06, 0.07), G + ["CREAM", "CAN_OPEN"], ["CLOSED"], 2.5,
                  [("bathroomcabinet", "INSIDE", 2), ("bathroomcounter", "ON", 1), ("floor:bathroom", "", 1)]),
    "toothbrush": ("Props", "Toothbrush", (0.02, 0.2, 0.03), G + ["RECIPIENT"], [], 1, [("bathroomcounter", "ON", 3), ("bathroomcabinet", "INSIDE", 2)]),
    "toothpaste": ("Props", "Toothpaste", (0.05, 0.04, 0.18), G + ["POURABLE", "CAN_OPEN", "CREAM"], ["CLOSED"], 1, [("bathroomcabinet", "INSIDE", 3), ("bathroomcounter", "ON", 2)]),
    "barsoap": ("Props", "SoapBar", (0.09, 0.04, 0.06), G + ["CREAM"], [], 1, [("bathroomcounter", "ON", 3), ("sink", "INSIDE", 1)]),
    "toiletpaper": ("Props", "ToiletRoll", (0.11, 0.1, 0.11), G + ["COVER_OBJECT"], [], 0.6, [("floor:bathroom", "", 1), ("bathroomcabinet", "INSIDE", 1)]),
    "cellphone": ("Props", "Phone", (0.07, 0.01, 0.15), G + ["HAS_SWITCH", "HAS_PLUG"], ["OFF"], 2.5,
                  [("nightstand", "ON", 3), ("desk", "ON", 2), ("bed", "ON", 1), ("sofa", "ON", 1)]),
    "remotecontrol": ("Props", "Remote", (0.05, 0.03, 0.2), G + ["HAS_SWITCH"], ["OFF"], 2.5, [("coffeetable", "ON", 3), ("sofa", "ON", 2), ("tvstand", "ON", 2)]),
    "mouse": ("Electronics", "Mouse", (0.07, 0.04, 0.11), G + ["HAS_PLUG"], [], 1.3, [("mousemat", "ON", 3), ("desk", "ON", 1), ("bookshelf", "INSIDE", 1)]),
    "keyboard": ("Electronics", "Keyboard", (0.45, 0.03, 0.15), G + ["HAS_PLUG"], [], 1.3, [("desk", "ON", 1)]),
    "radio": ("Electronics", "Radio", (0.3, 0.15, 0.1), G + ["HAS_SWITCH", "HAS_PLUG"], ["OFF"], 1, [("kitchencounter", "ON", 1), ("nightstand", "ON", 1), ("bookshelf", "INSIDE", 1)]),
    "wallphone": ("Electronics", "HandsetPhone", (0.1, 0.2, 0.06), G + ["HAS_SWITCH"], ["OFF"], 1, [("wall:kitchen", "", 1), ("wall:livingroom", "", 1)]),
}
DISTRACTOR_TOTAL = (100, 180)

# (human name, grid cells of the rooms (col, row), room classes, number of extra doors beyond a spanning tree).
# One apartment of five has a second bedroom, as one real apartment of five does.
LAYOUTS = [
    ("Square flat", [(0, 0), (1, 0), (0, 1), (1, 1)], ROOMS, 0),
    ("Railroad flat", [(0, 0), (1, 0), (2, 0), (3, 0)], ROOMS, 0),
    ("L-shaped flat", [(0, 0), (1, 0), (2, 0), (0, 1)], ROOMS, 0),
    ("Two-bedroom flat", [(0, 0), (1, 0), (2, 0), (1, 1), (2, 1)], ROOMS + ["bedroom"], 0),
    ("Loop flat", [(0, 0), (1, 0), (0, 1), (1, 1)], ROOMS, 1),
]

# Goal priors: how often each goal shape occurs in the real episodes (household_stats.py). A
# scenario's goal is drawn from these restricted to the goals its apartment can satisfy.
SETUP_TABLE = {"table": [("kitchentable", 7), ("coffeetable", 5)], "glass": [("wineglass", 2), ("waterglass", 1)],
               "n": [(1, 4), (2, 5), (3, 3)]}
PREPARE_FOOD = {"target": [("on", "kitchentable", 6), ("inside", "stove", 4)], "third": [("pudding", 6), ("cupcake", 4)],
                "n": [(1, 2), (2, 6), (3, 2)]}
# put_fridge / put_dishwasher: how many classes (the goal asks for every object of them), total size bounds
PUT = {"put_fridge": (FOODS, "fridge", [(1, 1), (2, 8), (3, 1)]),
       "put_dishwasher": (DISHES, "dishwasher", [(1, 2), (2, 5), (3, 2)])}
PUT_SIZE = (3, 7)


def r3(v):
    return round(v, 3) + 0.0


def feasible_goals(task, counts, ids):
    """Every goal of `task` the apartment can satisfy, with its prior weight: [(goal dict, weight)].

    `counts` are the objects per goal class (none starts at a goal target), `ids` the target ids."""
    out = []
    if task == "setup_table":
        for (table, wt), (glass, wg), (n, wn) in itertools.product(*SETUP_TABLE.values()):
            if all(counts[c] >= n for c in ["plate", "cutleryfork", glass]):
                out.append(({"on_%s_%d" % (c, ids[table]): n for c in ["plate", "cutleryfork", glass]}, wt * wg * wn))
    elif task == "prepare_food":
        for (rel, tgt, wt), (third, w3), (n, wn) in itertools.product(*PREPARE_FOOD.values()):
            if all(counts[c] >= n for c in ["apple", "salmon", third]):
                out.append(({"%s_%s_%d" % (rel, c, ids[tgt]): n for c in ["apple", "salmon", third]}, wt * w3 * wn))
    else:
        pool, tgt, sizes = PUT[task]
        for m, wm in sizes:
            subsets = list(itertools.combinations(pool, m))
            for sub in subsets:
                size = sum(counts[c] for c in sub)
                if min(counts[c] for c in sub) >= 1 and PUT_SIZE[0] <= size <= PUT_SIZE[1]:
                    out.append(({"inside_%s_%d" % (c, ids[tgt]): counts[c] for c in sub}, wm / len(subsets)))
    return out


def draw(rng, pairs):
    """One key of [(key, weight)] by weight."""
    return rng.choices([k for k, _ in pairs], weights=[w for _, w in pairs])[0]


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

    def build(self, extra_task):
        rng = self.rng
        self.name, cells, classes, extra = LAYOUTS[self.env_id]
        ncol, nrow = max(c for c, _ in cells) + 1, max(r for _, r in cells) + 1
        q = lambda lo, hi: rng.randint(lo * 20, hi * 20) / 20  # 5 cm grid keeps shared walls exact
        widths, depths = [q(4.5, 7.5) for _ in range(ncol)], [q(4.5, 7) for _ in range(nrow)]
        ox, oz = q(-12, -2), q(-12, -2)
        order = classes[:]
        rng.shuffle(order)
        self.rooms, grid = [], {}  # rooms: [(id, class)] in node order
        for cls, (c, r) in zip(order, cells):
            x0, z0 = ox + sum(widths[:c]), oz + sum(depths[:r])
            w, d = widths[c], depths[r]
            rid = self.node("Rooms", cls, "GOMA_ROO_%s_%02d" % (cls.capitalize(), rng.randint(1, 5)),
                            [x0 + w / 2, 0.0, z0 + d / 2], (w, 3.0, d), [], [], y_bottom=-0.25)
            self.box[rid] = (x0, x0 + w, z0, z0 + d, 0.0, 3.0)
            self.rooms.append((rid, cls))
            grid[(c, r)] = rid
        self.room_class = dict(self.rooms)
        self.doors(grid, extra)
        self.furnish()
        self.fixtures()
        self.populate(extra_task)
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

    def spot(self, room, sz, mount, layer, y=None):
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
                if y is None:
                    y = 1.45 if mount == "wall" else 0.0
                return [px, y, pz], s
        return None, sz

    def on_top(self, host, sz, slot=None):
        """A position ON the host's top face: at the slot offset along its long side, else random."""
        H = self.box[host]
        long_x = H[1] - H[0] >= H[3] - H[2]
        if not long_x:
            sz = (sz[2], sz[1], sz[0])
        if slot is not None:
            ext = sz[0] if long_x else sz[2]
            at = (H[0] if long_x else H[2]) + slot + 0.1 + ext / 2
            pos = [at, H[5], (H[2] + H[3]) / 2] if long_x else [(H[0] + H[1]) / 2, H[5], at]
            return pos, sz, ext + 0.1
        mx, mz = max(0.0, (H[1] - H[0] - sz[0]) / 2 * 0.9), max(0.0, (H[3] - H[2] - sz[2]) / 2 * 0.9)
        return [(H[0] + H[1]) / 2 + self.rng.uniform(-mx, mx), H[5], (H[2] + H[3]) / 2 + self.rng.uniform(-mz, mz)], sz, 0

    def prefab(self, cat, stem):
        tag = {"Appliances": "APP", "Furniture": "FUR", "Electronics": "ELE", "Lamps": "LMP", "Decor": "DEC",
               "Windows": "WIN"}.get(cat, "PRO")
        return "GOMA_%s_%s_%02d" % (tag, stem, self.rng.randint(1, 9 if tag != "PRO" else 4))

    def furnish(self):
        rng = self.rng
        self.furn = []  # (id, class, room id)
        self.layers = {}
        bedrooms = [rid for rid, c in self.rooms if c == "bedroom"]
        cabinet_room = rng.choice([next(rid for rid, c in self.rooms if c == "livingroom"), bedrooms[0]])
        for rid, room in self.rooms:
            layers = {"floor": list(self.keepout[rid]), "wall": list(self.keepout[rid])}  # keep doorways clear
            self.layers[rid] = layers
            slot = {}
            for cls, choices in ROOM_FURN[room]:
                cat, stem, size, props, states, mount = FURN[cls]
                n = int(rid == cabinet_room) if cls == "cabinet" else rng.choice(choices)
                required = min(choices) if choices else n
                for k in range(n):
                    sz = tuple(v * rng.uniform(0.92, 1.08) for v in size)
                    prefab = self.prefab(cat, stem)
                    host = None
                    if mount in ("counter", "desk"):  # appliances side by side on the first counter; mats on desks
                        hosts = [f for f, c, r in self.furn if r == rid and c == ("kitchencounter" if mount == "counter" else "desk")]
                        host = hosts[0] if mount == "counter" else (rng.choice(hosts) if hosts else None)
                        if host is None or host in slot and mount == "desk":
                            continue
                        pos, sz, used = self.on_top(host, sz, slot.get(host, 0.0))
                        slot[host] = slot.get(host, 0.0) + used
                    else:
                        pos, sz = self.spot(self.box[rid], sz, mount, layers["wall" if mount == "wall" else "floor"])
                        if pos is None:
                            if k < required:
                                raise SystemExit("apartment %d: no room for a required %s" % (self.env_id, cls))
                            continue  # room is full: skip this optional piece
                    fid = self.node(cat, cls, prefab, pos, sz, props, states)
                    self.edge(fid, "INSIDE", rid)
                    if host is not None:
                        self.edge(fid, "ON", host)
                    self.furn.append((fid, cls, rid))
        kitchen = next(rid for rid, c in self.rooms if c == "kitchen")
        living = next(rid for rid, c in self.rooms if c == "livingroom")
        first = lambda c, r: next(f for f, cl, rm in self.furn if cl == c and rm == r)
        self.ids = {"kitchentable": first("kitchentable", kitchen), "coffeetable": first("coffeetable", living),
                    "fridge": first("fridge", kitchen), "dishwasher": first("dishwasher", kitchen),
                    "stove": first("stove", kitchen)}

    def fixtures(self):
        rng = self.rng
        for rid, room in self.rooms:
            layers = self.layers[rid]
            pieces = [(f, c) for f, c, r in self.furn if r == rid]
            for cls, (cat, stem, size, props, states, mount, counts) in FIXTURES.items():
                where = mount.split(" ", 1)
                if len(where) == 1:
                    jobs = [None] * rng.choice(counts)
                else:
                    hosts = [f for f, c in pieces if c == where[1]]
                    jobs = [h for h in hosts for _ in range(rng.choice(counts))] if where[0] == "in" else \
                        [h for h in hosts if rng.random() < counts]
                for host in jobs:
                    sz = tuple(v * rng.uniform(0.92, 1.08) for v in size)
                    if mount == "ceiling":
                        R = self.box[rid]
                        pos = [rng.uniform(R[0] + 1, R[1] - 1), 3.0 - sz[1], rng.uniform(R[2] + 1, R[3] - 1)]
                    elif mount == "wall":
                        pos, sz = self.spot(self.box[rid], sz, "edge", layers["wall"], FIX_HEIGHT[cls])
                    elif mount == "floor":
                        pos, sz = self.spot(self.box[rid], sz, "edge", layers["floor"])
                    elif where[0] == "on":
                        pos, sz, _ = self.on_top(host, sz)
                    else:  # drawers inside a wardrobe or counter, or a hood above the stove
                        H = self.box[host]
                        y = H[5] + 0.75 if where[0] == "above" else rng.uniform(H[4] + 0.1, max(H[4] + 0.1, H[5] - sz[1] - 0.05))
                        pos = [(H[0] + H[1]) / 2, y, (H[2] + H[3]) / 2]
                    if pos is None:
                        continue
                    fid = self.node(cat, cls, self.prefab(cat, stem), pos, sz, props, states)
                    self.edge(fid, "INSIDE", rid)
                    if where[0] == "on":
                        self.edge(fid, "ON", host)

    def place(self, cls, spec, host, rel):
        """One grabbable object: ON/INSIDE a furniture id, or (host = ("floor"|"wall", room id)) in a room."""
        rng = self.rng
        cat, stem, size, props, states = spec
        if isinstance(host, tuple):
            how, rid = host
            R = self.box[rid]
            if how == "floor":
                pos = [rng.uniform(R[0] + 0.4, R[1] - 0.4), 0.0, rng.uniform(R[2] + 0.4, R[3] - 0.4)]
            else:
                pos, _ = self.spot(R, size, "edge", [], 1.5)
        else:
            rid = next(r for f, _, r in self.furn if f == host)
            H = self.box[host]
            mx, mz = max(0.0, (H[1] - H[0] - size[0]) / 2 * 0.9), max(0.0, (H[3] - H[2] - size[2]) / 2 * 0.9)
            y = H[5] if rel == "ON" else H[4] + 0.05
            pos = [(H[0] + H[1]) / 2 + rng.uniform(-mx, mx), y, (H[2] + H[3]) / 2 + rng.uniform(-mz, mz)]
        oid = self.node(cat, cls, self.prefab(cat, stem), pos, size, props, states)
        if not isinstance(host, tuple):
            self.edge(oid, rel, host)
        self.edge(oid, "INSIDE", rid)
        return oid

    def populate(self, extra_task):
        rng = self.rng
        # Goal-class objects: counts first (redrawn until every goal type has a satisfiable goal,
        # and the repeated one two), then a place for each.
        while True:
            counts = {c: draw(rng, list(enumerate(CLASS_COUNT_WEIGHTS))) for c in GOAL_CLASSES}
            n_goals = {t: len(feasible_goals(t, counts, self.ids)) for t in TASKS}
            if all(n_goals[t] >= (2 if t == extra_task else 1) for t in TASKS):
                break
        self.counts = counts
        targets = {"dish": {self.ids["kitchentable"], self.ids["coffeetable"], self.ids["dishwasher"]},
                   "food": {self.ids["kitchentable"], self.ids["coffeetable"], self.ids["fridge"], self.ids["stove"]}}
        by_room = {c: [rid for rid, rc in self.rooms if rc == c] for c in ROOMS}
        n = sum(counts.values())
        hidden, floor = int(n * rng.uniform(*HIDDEN_SHARE) + rng.random()), int(n * FLOOR_SHARE + rng.random())
        kinds = ["hidden"] * hidden + ["floor"] * floor + ["surface"] * (n - hidden - floor)
        rng.shuffle(kinds)
        for cls in GOAL_CLASSES:
            group = "dish" if cls in DISHES else "food"
            used = []  # (kind, host) of this class so far
            for _ in range(counts[cls]):
                kind = kinds.pop()
                same = [h for k, h in used if k == kind]
                if same and rng.random() < SAME_HOST:
                    host = rng.choice(same)
                elif kind == "floor":
                    host = ("floor", rng.choice(by_room[draw(rng, HOSTS[group]["floor"])]))
                else:
                    ok = [(f, fc) for f, fc, r in self.furn if f not in targets[group] and self.room_class[r] != "bathroom"]
                    weight = dict(HOSTS[group][kind])
                    per = Counter(fc for _, fc in ok if fc in weight)
                    host = draw(rng, [(f, weight[fc] / per[fc]) for f, fc in ok if fc in weight])
                used.append((kind, host))
                self.place(cls, GOAL_OBJ[cls], host, {"hidden": "INSIDE", "surface": "ON", "floor": ""}[kind])
        # Distractors.
        total = rng.randint(*DISTRACTOR_TOTAL)
        classes = list(DISTRACTORS)
        picks = rng.choices(classes, weights=[DISTRACTORS[c][5] for c in classes], k=total)
        for cls in classes:
            cat, stem, size, props, states, _, hosts = DISTRACTORS[cls]
            cands = []
            for h, rel, w in hosts:
                if ":" in h:
                    how, room = h.split(":")
                    rs = by_room[room]
                    cands += [(((how, r), rel), w / len(rs)) for r in rs]
                else:
                    fs = [f for f, fc, _ in self.furn if fc == h]
                    cands += [((f, rel), w / len(fs)) for f in fs]
            if not cands:
                continue  # no host of this class in the apartment
            for _ in range(picks.count(cls)):
                host, rel = draw(rng, cands)
                self.place(cls, (cat, stem, size, props, states), host, rel)


def make_goal(rng, apt, task, previous):
    """A goal of `task` by its prior, among those the apartment can satisfy and not drawn before."""
    goals = [(g, w) for g, w in feasible_goals(task, apt.counts, apt.ids) if g not in previous]
    return goals[draw(rng, [(i, w) for i, (_, w) in enumerate(goals)])][0]


def dump(path, obj):
    """JSON with one node / edge / scenario a line: compact, diffable, deterministic."""
    def lines(items):
        return "[\n" + ",\n".join("  " + json.dumps(x) for x in items) + "\n ]"
    with open(path, "w") as f:
        if isinstance(obj, list):
            f.write(lines(obj)[:-2] + "]\n")
        else:
            g = obj["init_graph"]
            head = json.dumps({k: v for k, v in obj.items() if k != "init_graph"})[:-1]
            f.write('%s, "init_graph": {\n "nodes": %s,\n "edges": %s}}\n' % (head, lines(g["nodes"]), lines(g["edges"])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out", default=os.path.join(here, "..", "crates", "goma-envs", "data", "household"))
    out = ap.parse_args().out
    os.makedirs(os.path.join(out, "apartments"), exist_ok=True)
    srng = random.Random(SEED)
    scenarios = []
    for k in range(len(LAYOUTS)):
        extra = TASKS[k % len(TASKS)]  # 4 goal types + one extra variant (rotating type)
        apt = Apartment(k)
        dump(os.path.join(out, "apartments", "apt_%d.json" % k), apt.build(extra))
        previous = []
        for task in TASKS + [extra]:
            goal = make_goal(srng, apt, task, previous)
            previous.append(goal)
            scenarios.append({"task_id": len(scenarios), "task_name": task, "env_id": k,
                              "init_rooms": srng.sample(ROOMS, 2), "task_goal": {"0": goal, "1": {}}})
    dump(os.path.join(out, "scenarios.json"), scenarios)


if __name__ == "__main__":
    main()
