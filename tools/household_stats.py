#!/usr/bin/env python3
"""Statistics of household apartments and goals, one column per data source.

    python3 tools/household_stats.py [SOURCE ...]

A SOURCE is a folder of WAH episode files (*.json / *.json.gz, e.g. the real VirtualHome episodes)
or a built-in data folder (apartments/apt_*.json + scenarios.json, as written by
gen_household.py). Default: the built-in data of this repository.

Graphs are read the way goma loads them (crates/goma-envs/src/household/episode.rs): floor, wall,
ceiling and character nodes dropped, INSIDE reduced to the innermost parent. Places are counted the
way goma's `Layout` counts them (layout.rs): non-grabbable, non-door, non-room nodes that are
CONTAINERS + CAN_OPEN ("openable"), CONTAINERS only ("open container") or SURFACES only
("surface"). A goal-class object's location is its innermost non-room INSIDE parent, else its ON
parent, else the room floor; it is "hidden" when it is inside a CLOSED container (directly or
through what it stands on or in, as layout.rs `hidden`).

Apartment rows are per apartment (real episodes of one env_id share the furniture but not the
object placement, so each apartment's value is the mean over its episodes), reported as
mean ± sd over apartments and [min, max]; with --per-graph, per distinct scene graph instead (one
per real episode, one per built-in apartment), which shows the real per-episode spread. Goal rows
are per episode / scenario; "available" counts the objects of the class not already at the target.
"CAN_OPEN+CONTAINERS nodes, any" counts grabbable ones too (laundry piles, boxes, folders), which
goma's Layout does not treat as places.

    python3 tools/household_stats.py /work/shared/virtualhome/episodes crates/goma-envs/data/household
"""
import glob
import gzip
import json
import os
import re
import statistics
import sys
from collections import Counter, defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOMS = ["kitchen", "livingroom", "bedroom", "bathroom"]
GOAL_CLASSES = ["plate", "cutleryfork", "wineglass", "waterglass", "apple", "salmon", "pudding", "cupcake"]
TASKS = ["setup_table", "put_fridge", "prepare_food", "put_dishwasher"]
PRED = re.compile(r"^(on|inside)_([a-z]+)_(\d+)$")


def read_json(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return json.load(f)


def load_source(src):
    """[(env_id, graph, task_name, goal dict)] for a source folder."""
    if os.path.isfile(os.path.join(src, "scenarios.json")):
        apts = {}
        for p in sorted(glob.glob(os.path.join(src, "apartments", "*.json"))):
            a = read_json(p)
            apts[a["env_id"]] = a["init_graph"]
        return [(s["env_id"], apts[s["env_id"]], s["task_name"], s["task_goal"]["0"])
                for s in read_json(os.path.join(src, "scenarios.json"))]
    files = sorted(glob.glob(os.path.join(src, "*.json")) + glob.glob(os.path.join(src, "*.json.gz")))
    if not files:
        sys.exit("%s: no episodes and no scenarios.json" % src)
    out = []
    for p in files:
        d = read_json(p)
        out.append((d["env_id"], d["init_graph"], d["task_name"], d["task_goal"]["0"]))
    return out


class Graph:
    def __init__(self, g):
        self.nodes = {n["id"]: n for n in g["nodes"]
                      if n["class_name"].lower() not in ("floor", "wall", "ceiling") and n["category"] != "Characters"}
        self.ins, self.on = defaultdict(list), defaultdict(list)
        for e in g["edges"]:
            a, r, b = e["from_id"], e["relation_type"], e["to_id"]
            if a in self.nodes and b in self.nodes:
                if r == "INSIDE" and b not in self.ins[a]:
                    self.ins[a].append(b)
                elif r == "ON" and b not in self.on[a]:
                    self.on[a].append(b)
        self.rooms = {i for i, n in self.nodes.items() if n["category"] == "Rooms"}
        for i in list(self.ins):  # keep the innermost INSIDE parent (episode.rs keep_innermost_inside)
            ps = self.ins[i]
            if len(ps) > 1:
                anc = {q: self.ancestors(q) for q in ps}
                has_container = any(q not in self.rooms for q in ps)
                self.ins[i] = [p for p in ps if not any(q != p and p in anc[q] for q in ps)
                               and not (p in self.rooms and has_container)]

    def ancestors(self, i):
        out, todo = set(), [i]
        while todo:
            for p in self.ins[todo.pop()]:
                if p not in out:
                    out.add(p)
                    todo.append(p)
        return out

    def props(self, i):
        return set(p.upper() for p in self.nodes[i].get("properties", []))

    def states(self, i):
        return set(s.upper() for s in self.nodes[i].get("states", []))

    def cls(self, i):
        return self.nodes[i]["class_name"]

    def room_of(self, i):
        seen = 0
        while i is not None and seen < 64:
            if i in self.rooms:
                return i
            ps = self.ins[i]
            rs = [p for p in ps if p in self.rooms]
            i = rs[0] if rs else (ps[0] if ps else None)
            seen += 1
        return None

    def is_door(self, i):
        return self.nodes[i]["category"] == "Doors" or self.cls(i) in ("door", "doorjamb")

    def place_kind(self, i):
        if i in self.rooms:
            return "room"
        p = self.props(i)
        if self.is_door(i) or "GRABBABLE" in p:
            return None
        if "CONTAINERS" in p:
            return "openable" if "CAN_OPEN" in p else "container"
        return "surface" if "SURFACES" in p else None

    def location(self, i, depth=0):
        """(relation, place id) of an object, following what it stands on/in when that is no place."""
        if depth > 8:
            return None
        inner = [p for p in self.ins[i] if p not in self.rooms]
        for rel, ps in (("INSIDE", inner), ("ON", self.on[i])):
            if ps:
                p = ps[0]
                return (rel, p) if self.place_kind(p) else self.location(p, depth + 1)
        return ("FLOOR", self.room_of(i))

    def hidden(self, i):
        cur = i
        for _ in range(8):
            if any(p not in self.rooms and "CLOSED" in self.states(p) for p in self.ins[cur]):
                return True
            ps = [p for p in self.ins[cur] if p not in self.rooms] or self.on[cur]
            if ps and ("GRABBABLE" in self.props(ps[0]) or "CONTAINERS" in self.props(ps[0])):
                cur = ps[0]
            else:
                return False
        return False


def apartment_stats(G):
    s = Counter()
    rcls = {r: G.cls(r) for r in G.rooms}
    s["rooms"] = len(G.rooms)
    s["nodes"] = len(G.nodes)
    kinds = {i: G.place_kind(i) for i in G.nodes}
    for i, k in kinds.items():
        if k in ("openable", "container", "surface"):
            s["places: " + k] += 1
            r = G.room_of(i)
            if r is not None and k in ("openable", "surface"):
                s["%s / %s room" % (k, rcls[r])] += 1
    for c in ROOMS:  # per room of that class (one real apartment has two bedrooms)
        n = sum(1 for r in G.rooms if rcls[r] == c)
        for k in ("openable", "surface"):
            s["%s / %s room" % (k, c)] = s["%s / %s room" % (k, c)] / n if n else 0
    goal_objs = [i for i in G.nodes if G.cls(i) in GOAL_CLASSES and "GRABBABLE" in G.props(i)]
    s["goal-class objects"] = len(goal_objs)
    for c in GOAL_CLASSES:
        s["  " + c] = 0
    for i in goal_objs:
        s["  " + G.cls(i)] += 1
        loc = G.location(i)
        if G.hidden(i):
            where = "hidden (closed container)"
        elif loc and loc[0] == "FLOOR":
            where = "on a room floor"
        elif loc and kinds.get(loc[1]) == "surface" or loc and loc[0] == "ON":
            where = "on a surface"
        else:
            where = "in an open container"
        s["frac " + where] += 1
    for k in ("frac hidden (closed container)", "frac on a surface", "frac in an open container", "frac on a room floor"):
        s[k] = s[k] / len(goal_objs) if goal_objs else 0
    s["locations per goal class"] = statistics.mean(
        len({G.location(i) for i in goal_objs if G.cls(i) == c}) for c in GOAL_CLASSES)
    s["CAN_OPEN+CONTAINERS nodes, any"] = sum(1 for i in G.nodes if {"CAN_OPEN", "CONTAINERS"} <= G.props(i))
    dis = [i for i in G.nodes if "GRABBABLE" in G.props(i) and G.cls(i) not in GOAL_CLASSES]
    s["distractors (other grabbables)"] = len(dis)
    for i in dis:
        loc = G.location(i)
        if G.hidden(i):
            where = "hidden"
        elif loc and loc[0] == "FLOOR":
            where = "on a room floor"
        elif loc and loc[0] == "ON":
            where = "on a surface"
        else:
            where = "in an open container"
        s["  frac " + where] += 1
    for k in ("hidden", "on a surface", "in an open container", "on a room floor"):
        s["  frac " + k] = s["  frac " + k] / len(dis) if dis else 0
    s["other nodes (fixtures)"] = sum(1 for i in G.nodes if "GRABBABLE" not in G.props(i) and not G.place_kind(i)
                                      and not G.is_door(i))
    return s


def goal_stats(G, task, goal):
    s = {"predicates": len(goal), "goal size (sum of counts)": sum(goal.values())}
    slack, ratio = [], []
    for p, n in goal.items():
        m = PRED.match(p)
        rel, c, t = m.group(1).upper(), m.group(2), int(m.group(3))
        same = [i for i in G.nodes if G.cls(i) == c and "GRABBABLE" in G.props(i)]
        free = [i for i in same if G.location(i) != (rel, t)]
        slack.append(len(free) - n)
        ratio.append(n / len(free) if free else float("inf"))
    s["min (available - needed)"] = min(slack)
    s["needed / available"] = statistics.mean(ratio)
    s["target"] = "%s %s" % (PRED.match(next(iter(goal))).group(1), G.cls(int(PRED.match(next(iter(goal))).group(3))))
    return s


def summarize(src, per_graph):
    eps = load_source(src)
    per_apt, goals = defaultdict(list), defaultdict(list)
    graphs = {}
    for env, g, task, goal in eps:
        key = id(g)
        if key not in graphs:
            graphs[key] = Graph(g)
            per_apt[key if per_graph else env].append(apartment_stats(graphs[key]))
        goals[task].append(goal_stats(graphs[key], task, goal))
    apts = {}
    for env, rows in per_apt.items():
        keys = {k for r in rows for k in r}
        apts[env] = {k: statistics.mean(r.get(k, 0) for r in rows) for k in keys}
    return {"apartments": apts, "goals": goals, "episodes": len(eps)}


def fmt(vals):
    vals = list(vals)
    if not vals:
        return "-"
    m = statistics.mean(vals)
    sd = statistics.pstdev(vals) if len(vals) > 1 else 0.0
    small = max(abs(v) for v in vals) <= 1.0 and any(v != int(v) for v in vals)
    f = "%.2f" if small else "%.1f"
    return (f + " ± " + f + " [" + f + ", " + f + "]") % (m, sd, min(vals), max(vals))


def main():
    args = sys.argv[1:]
    per_graph = "--per-graph" in args
    srcs = [a for a in args if a != "--per-graph"] or [os.path.join(HERE, "..", "crates", "goma-envs", "data", "household")]
    res = [summarize(s, per_graph) for s in srcs]
    names = [os.path.basename(os.path.normpath(s)) or s for s in srcs]
    names = ["%s (%d %s, %d eps)" % (n, len(r["apartments"]), "graphs" if per_graph else "apts", r["episodes"])
             for n, r in zip(names, res)]
    w = max(34, *(len(n) + 2 for n in names))
    keys = ["rooms", "nodes", "places: openable", "places: container", "places: surface"]
    keys += ["%s / %s room" % (k, c) for k in ("openable", "surface") for c in ROOMS]
    keys += ["goal-class objects"] + ["  " + c for c in GOAL_CLASSES]
    keys += ["frac hidden (closed container)", "frac on a surface", "frac in an open container", "frac on a room floor",
             "locations per goal class", "CAN_OPEN+CONTAINERS nodes, any", "distractors (other grabbables)",
             "  frac hidden", "  frac on a surface", "  frac in an open container", "  frac on a room floor",
             "other nodes (fixtures)"]
    unit = "graph" if per_graph else "apartment"
    print("%-36s" % ("per %s: mean ± sd [min, max]" % unit) + "".join(n.ljust(w) for n in names))
    for k in keys:
        print("%-36s" % k + "".join(fmt(a.get(k, 0) for a in r["apartments"].values()).ljust(w) for r in res))
    print()
    print("%-36s" % "per goal: mean ± sd [min, max]" + "".join(n.ljust(w) for n in names))
    for task in TASKS + ["all"]:
        print(task)
        for k in ["predicates", "goal size (sum of counts)", "min (available - needed)", "needed / available"]:
            print("%-36s" % ("  " + k) + "".join(fmt(g[k] for t, gs in r["goals"].items() if task in (t, "all")
                                                  for g in gs).ljust(w) for r in res))
        print("%-36s" % "  targets" + "".join(", ".join("%s %d" % kv for kv in sorted(Counter(
            g["target"] for t, gs in r["goals"].items() if task in (t, "all") for g in gs).items())).ljust(w)
            for r in res))


if __name__ == "__main__":
    main()
