#!/usr/bin/env python3
"""Validate goma's built-in household data (apartments + scenarios) written by gen_household.py.

    python3 tools/check_household.py [DATA_DIR]   # default crates/goma-envs/data/household
Also regenerates the data into a temp dir and checks the files are byte-identical (up to date).
"""
import filecmp
import json
import os
import re
import subprocess
import sys
import tempfile
from collections import Counter, defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOMS = ["kitchen", "livingroom", "bedroom", "bathroom"]
FOODS = ["apple", "salmon", "pudding", "cupcake"]
GOAL_CLASSES = ["plate", "cutleryfork", "wineglass", "waterglass"] + FOODS
NODE_KEYS = ["id", "category", "class_name", "prefab_name", "obj_transform", "bounding_box", "properties", "states"]
RELS = {"INSIDE", "ON", "BETWEEN", "FACING"}
CATS = {"Rooms", "Doors", "Furniture", "Appliances", "Electronics", "Lamps", "Decor", "Windows", "Props", "Food"}
OPENABLE = {"CAN_OPEN", "CONTAINERS"}
# goal-class objects per class, distractors, openable / open-container / surface places per apartment
RANGES = {"goal class": (0, 8), "goal objects": (12, 34), "distractors": (90, 190), "openable": (12, 26),
          "container": (3, 10), "surface": (8, 22)}
TARGETS = {"dish": ("kitchentable", "coffeetable", "dishwasher"), "food": ("kitchentable", "coffeetable", "fridge", "stove")}
errors = []


def err(where, msg, bad=True):
    if bad:
        errors.append("%s: %s" % (where, msg))
    return bad


def vec(v, n):
    return isinstance(v, list) and len(v) == n and all(isinstance(x, (int, float)) for x in v)


def inside(p, box, tol=1e-6):
    c, s = box["center"], box["size"]
    return all(abs(p[i] - c[i]) <= s[i] / 2 + tol for i in (0, 2))


def xz_overlap(a, b):
    return all(abs(a["center"][i] - b["center"][i]) < (a["size"][i] + b["size"][i]) / 2 - 1e-3 for i in (0, 2))


def check_apartment(path, k):
    W = os.path.basename(path)
    d = json.load(open(path))
    if list(d) != ["env_id", "name", "init_graph"] or d["env_id"] != k or not d["name"]:
        err(W, "top-level keys / env_id / name wrong")
    nodes, edges = d["init_graph"]["nodes"], d["init_graph"]["edges"]
    by = {}
    for n in nodes:
        if list(n) != NODE_KEYS:
            err(W, "node keys %s" % list(n))
            continue
        err(W, "bad/duplicate id %r" % n["id"], not isinstance(n["id"], int) or n["id"] < 10 or n["id"] in by)
        by[n["id"]] = n
        t, b = n["obj_transform"], n["bounding_box"]
        err(W, "node %d transform/bbox malformed" % n["id"], not (vec(t["position"], 3) and vec(t["rotation"], 4)
            and vec(t["scale"], 3) and vec(b["center"], 3) and vec(b["size"], 3) and min(b["size"]) > 0))
        err(W, "node %d properties/states not unique UPPERCASE strings" % n["id"], any(not all(
            isinstance(x, str) and x == x.upper() for x in n[f]) or len(set(n[f])) != len(n[f]) for f in ("properties", "states")))
        err(W, "node %d category %s" % (n["id"], n["category"]), n["category"] not in CATS)
    out = defaultdict(list)
    seen = set()
    for e in edges:
        if err(W, "bad/dangling edge %s" % e, sorted(e) != ["from_id", "relation_type", "to_id"]
               or e["relation_type"] not in RELS or e["from_id"] not in by or e["to_id"] not in by):
            continue
        key = (e["from_id"], e["relation_type"], e["to_id"])
        err(W, "duplicate/self edge %s" % e, key in seen or e["from_id"] == e["to_id"])
        seen.add(key)
        out[e["from_id"]].append((e["relation_type"], e["to_id"]))
    cat = lambda c: [n for n in nodes if n["category"] in c]
    rooms = {n["id"]: n for n in cat(["Rooms"])}
    rc = Counter(n["class_name"] for n in rooms.values())
    err(W, "rooms must be %s, plus at most one more bedroom (have %s)" % (ROOMS, dict(rc)),
        set(rc) != set(ROOMS) or sum(rc.values()) - len(ROOMS) > (rc["bedroom"] == 2))
    rl = list(rooms.values())
    for i, a in enumerate(rl):
        err(W, "room %d has outgoing edges" % a["id"], out[a["id"]])
        for b in rl[i + 1:]:
            err(W, "rooms %s and %s overlap" % (a["class_name"], b["class_name"]), xz_overlap(a["bounding_box"], b["bounding_box"]))
    room_of = {}
    for n in nodes:
        if n["id"] in rooms:
            continue
        rs = [t for r, t in out[n["id"]] if r == "INSIDE" and t in rooms]
        if not err(W, "node %d (%s) inside %d rooms" % (n["id"], n["class_name"], len(rs)), len(rs) != 1):
            room_of[n["id"]] = rs[0]
            err(W, "node %d position outside its room" % n["id"], not inside(n["obj_transform"]["position"], rooms[rs[0]]["bounding_box"]))
    # doors and connectivity
    adj = defaultdict(set)
    for n in cat(["Doors"]):
        btw = [t for r, t in out[n["id"]] if r == "BETWEEN"]
        err(W, "door %d attributes" % n["id"], [n["class_name"], n["properties"], n["states"]] != ["door", ["CAN_OPEN"], ["OPEN"]])
        if not err(W, "door %d edges" % n["id"], len(set(btw)) != 2 or not set(btw) <= set(rooms)
                   or room_of.get(n["id"]) not in btw or len(out[n["id"]]) != 3):
            adj[btw[0]].add(btw[1])
            adj[btw[1]].add(btw[0])
    reach, todo = set(), [next(iter(rooms))]
    while todo:
        r = todo.pop()
        if r not in reach:
            reach.add(r)
            todo += adj[r]
    err(W, "floor plan not connected by doors", reach != set(rooms))
    # furniture and fixtures: every non-grabbable node that is no room or door
    furn = {n["id"]: n for n in nodes if n["category"] not in ("Rooms", "Doors") and "GRABBABLE" not in n["properties"]}
    for n in furn.values():
        for r, t in out[n["id"]]:
            err(W, "furniture %d bad edge %s %d" % (n["id"], r, t), r not in ("INSIDE", "ON") or r == "INSIDE" and t not in rooms
                or r == "ON" and (t not in furn or room_of.get(t) != room_of.get(n["id"])))
    for n in nodes:
        err(W, "openable container %d not CLOSED" % n["id"], OPENABLE <= set(n["properties"])
            and ("CLOSED" not in n["states"] or "OPEN" in n["states"]))
    floor = [n for n in furn.values() if len(out[n["id"]]) == 1 and n["obj_transform"]["position"][1] < 0.01]
    for i, a in enumerate(floor):
        for b in floor[i + 1:]:
            err(W, "floor furniture %d and %d overlap" % (a["id"], b["id"]),
                room_of.get(a["id"]) == room_of.get(b["id"]) and xz_overlap(a["bounding_box"], b["bounding_box"]))
    fc = Counter(n["class_name"] for n in furn.values())
    kind = {}  # place kinds as goma's Layout sees them
    for n in furn.values():
        p = set(n["properties"])
        kind[n["id"]] = ("openable" if "CAN_OPEN" in p else "container") if "CONTAINERS" in p else \
            "surface" if "SURFACES" in p else None
    kc = Counter(kind.values())
    for k in ("openable", "container", "surface"):
        lo, hi = RANGES[k]
        err(W, "%d %s places (want %d-%d)" % (kc[k], k, lo, hi), not lo <= kc[k] <= hi)
    for c in ["kitchentable", "kitchencounter", "fridge", "dishwasher", "stove", "microwave", "coffeetable", "sofa",
              "cabinet", "bed", "nightstand", "closet", "bathroomcabinet", "bathroomcounter", "toilet", "washingmachine"]:
        err(W, "missing %s" % c, fc[c] < 1)
    err(W, "cabinet count %d (want 1)" % fc["cabinet"], fc["cabinet"] != 1)
    err(W, "kitchencabinet count %d" % fc["kitchencabinet"], not 2 <= fc["kitchencabinet"] <= 8)
    first = {}  # the goal targets: the first of each class (kitchen / living room)
    for c, room in [("kitchentable", "kitchen"), ("coffeetable", "livingroom"), ("fridge", "kitchen"),
                    ("dishwasher", "kitchen"), ("stove", "kitchen")]:
        first[c] = next((n["id"] for n in furn.values() if n["class_name"] == c
                         and rooms.get(room_of.get(n["id"]), {}).get("class_name") == room), None)
        err(W, "no %s in the %s" % (c, room), first[c] is None)
    # objects: every grabbable node, in one room, INSIDE or ON one place of it or on its floor / a wall
    objs = {n["id"]: n for n in nodes if "GRABBABLE" in n["properties"]}
    loc = {}
    for n in objs.values():
        err(W, "object %d not GRABBABLE+MOVABLE" % n["id"], not {"GRABBABLE", "MOVABLE"} <= set(n["properties"]))
        err(W, "object %d category %s" % (n["id"], n["category"]), n["category"] in ("Rooms", "Doors"))
        host = [(r, t) for r, t in out[n["id"]] if t not in rooms]
        if err(W, "object %d needs at most one host edge + one room edge" % n["id"], len(host) > 1
               or len(out[n["id"]]) != len(host) + 1):
            continue
        if not host:
            loc[n["id"]] = ("FLOOR", room_of.get(n["id"]))
            continue
        (r, t), h = host[0], furn.get(host[0][1], {"properties": [], "states": []})
        err(W, "object %d: bad host %s %d" % (n["id"], r, t), room_of.get(t) != room_of.get(n["id"]) or not (
            r == "INSIDE" and kind.get(t) == "openable" and "CLOSED" in h["states"]
            or r == "INSIDE" and kind.get(t) == "container" or r == "ON" and "SURFACES" in h["properties"]))
        loc[n["id"]] = (r, t)
    oc = Counter(n["class_name"] for n in objs.values())
    lo, hi = RANGES["goal class"]
    for c in GOAL_CLASSES:
        err(W, "goal class %s: %d objects (want %d-%d)" % (c, oc[c], lo, hi), not lo <= oc[c] <= hi)
        group = "food" if c in FOODS else "dish"
        for o in objs.values():
            if o["class_name"] != c:
                continue
            err(W, "goal-class object %d (%s) starts at a goal target" % (o["id"], c),
                loc.get(o["id"], (None, None))[1] in [first[t] for t in TARGETS[group]])
            err(W, "goal-class object %d (%s) in the bathroom" % (o["id"], c),
                rooms.get(room_of.get(o["id"]), {}).get("class_name") == "bathroom")
    ngoal = sum(oc[c] for c in GOAL_CLASSES)
    ndis = len(objs) - ngoal
    for what, v in (("goal objects", ngoal), ("distractors", ndis)):
        lo, hi = RANGES[what]
        err(W, "%d %s (want %d-%d)" % (v, what, lo, hi), not lo <= v <= hi)
    return {"nodes": by, "objs": objs, "loc": loc, "name": d["name"],
            "stats": (len(rooms), len(cat(["Doors"])), kc["openable"], kc["container"], kc["surface"], ngoal, ndis)}


def check_scenarios(path, apts):
    W = "scenarios.json"
    sc = json.load(open(path))
    if err(W, "want a list of 25 scenarios", not isinstance(sc, list) or len(sc) != 25):
        return []
    pred = re.compile(r"^(on|inside)_([a-z]+)_(\d+)$")
    dishes = {"plate", "cutleryfork", "wineglass", "waterglass"}
    allowed = {"setup_table": [("on", dishes, {"kitchentable", "coffeetable"})],
               "put_fridge": [("inside", set(FOODS), {"fridge"})],
               "prepare_food": [("on", set(FOODS), {"kitchentable", "coffeetable"}), ("inside", set(FOODS), {"stove"})],
               "put_dishwasher": [("inside", dishes, {"dishwasher"})]}
    ids, per_env, goals_of = set(), defaultdict(list), defaultdict(list)
    for i, s in enumerate(sc):
        w = "%s[%d]" % (W, i)
        if err(w, "keys %s" % list(s), list(s) != ["task_id", "task_name", "env_id", "init_rooms", "task_goal"]) or \
                err(w, "env_id/task_name invalid", s["env_id"] not in apts or s["task_name"] not in allowed):
            continue
        err(w, "task_id not a distinct int", not isinstance(s["task_id"], int) or s["task_id"] in ids)
        ids.add(s["task_id"])
        per_env[s["env_id"]].append(s["task_name"])
        ir = s["init_rooms"]
        err(w, "init_rooms %s" % ir, not (isinstance(ir, list) and len(ir) == 2 and ir[0] != ir[1] and set(ir) <= set(ROOMS)))
        g = s["task_goal"]
        if err(w, "task_goal must be {'0': {...}, '1': {}}", list(g) != ["0", "1"] or g["1"] != {} or not g["0"]):
            continue
        A = apts[s["env_id"]]
        total, targets = 0, set()
        for p, cnt in g["0"].items():
            m = pred.match(p)
            if err(w, "bad predicate %s: %r" % (p, cnt), not m or not isinstance(cnt, int) or cnt < 1):
                continue
            r, c, t = m.group(1), m.group(2), int(m.group(3))
            targets.add(t)
            total += cnt
            if err(w, "predicate %s not allowed for %s" % (p, s["task_name"]), not any(
                    r == rel and c in classes and A["nodes"].get(t, {}).get("class_name") in tclasses
                    for rel, classes, tclasses in allowed[s["task_name"]])):
                continue
            same = [o for o in A["objs"].values() if o["class_name"] == c]
            there = [o for o in same if A["loc"].get(o["id"]) == (r.upper(), t)]
            err(w, "%s unsatisfiable: %d available" % (p, len(same) - len(there)), len(same) - len(there) < cnt)
            err(w, "%s: %d objects already at target" % (p, len(there)), there)
        err(w, "want one target and 3-9 goal objects (got %d)" % total, len(targets) != 1 or not 3 <= total <= 9)
        err(w, "setup_table needs plate, fork and a glass", s["task_name"] == "setup_table" and len(g["0"]) != 3)
        err(w, "goal repeats an earlier scenario's goal in this apartment", g["0"] in goals_of[s["env_id"]])
        goals_of[s["env_id"]].append(g["0"])
    for k in apts:
        err(W, "env %d must have all 4 task types + 1 extra (has %s)" % (k, per_env[k]),
            sorted(set(per_env[k])) != sorted(allowed) or len(per_env[k]) != 5)
    return sc


def main():
    data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "crates", "goma-envs", "data", "household")
    apts = {k: check_apartment(os.path.join(data, "apartments", "apt_%d.json" % k), k) for k in range(5)}
    sc = check_scenarios(os.path.join(data, "scenarios.json"), apts)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, os.path.join(HERE, "gen_household.py"), "--out", tmp], check=True)
        names = ["scenarios.json"] + ["apartments/apt_%d.json" % k for k in range(5)]
        _, bad, missing = filecmp.cmpfiles(data, tmp, names, shallow=False)
        err("determinism", "regenerated files differ: %s" % (bad + missing), bad or missing)
    for k, a in apts.items():
        print("apt_%d %-16s rooms=%d doors=%d openable=%d open_containers=%d surfaces=%d goal_objects=%d distractors=%d"
              % ((k, a["name"]) + a["stats"]))
    for i, s in enumerate(sc):
        print("%2d task_id=%-2d env=%d %-14s rooms=%-22s %s" % (i, s["task_id"], s["env_id"], s["task_name"],
              ",".join(s["init_rooms"]), " ".join("%s=%d" % kv for kv in s["task_goal"]["0"].items())))
    if errors:
        print("\n".join(["FAILED:"] + errors))
        sys.exit(1)
    print("OK: household data valid")


if __name__ == "__main__":
    main()
