"""Problem generator for the classic-domain collection in bench/domains/.

Each family folder holds one ``domain.pddl`` written for robarch (encodings
of the well-known benchmark families in our own words, not copies of
competition files); this script writes scaled problems for them. Problems
are a function of (family, size, seed) only, so the same arguments give the
same bytes.

    .venv/bin/python bench/domains/generate.py OUT [--families a,b] [--sizes 1,2,3] [--seed 0]

writes ``OUT/<family>/domain.pddl`` (a copy) and ``OUT/<family>/p<size>.pddl``.
``bench/symbolic.py --foreign`` calls :func:`instances` directly.
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _problem(name: str, domain: str, objects: dict[str, list[str]], init: list[str], goal: list[str], metric: bool = False) -> str:
    objs = "\n    ".join(' '.join(names) + ("" if t == "object" else f" - {t}") for t, names in objects.items() if names)
    lines = [f"(define (problem {name}) (:domain {domain})", f"  (:objects\n    {objs})", "  (:init"]
    lines += [f"    {f}" for f in init]
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(goal) + "))")
    if metric:
        lines.append("  (:metric minimize (total-cost))")
    return "\n".join(lines) + ")\n"


def gripper(n: int, rng: random.Random) -> str:
    balls = [f"ball{i}" for i in range(1, 2 * n + 3)]
    rooms = ["rooma", "roomb"]
    init = [f"(room {r})" for r in rooms] + ["(hand left)", "(hand right)", "(free left)", "(free right)", "(robot-at rooma)"]
    init += [f"(ball {b})" for b in balls] + [f"(ball-at {b} rooma)" for b in balls]
    # untyped: every name is an object
    objs = {"object": rooms + ["left", "right"] + balls}
    return _problem(f"gripper-{n}", "gripper-f", objs, init, [f"(ball-at {b} roomb)" for b in balls])


def blocks(n: int, rng: random.Random) -> str:
    k = 3 + 2 * n
    names = [f"b{i}" for i in range(1, k + 1)]

    def towers():
        order = names[:]
        rng.shuffle(order)
        out, cur = [], []
        for b in order:
            cur.append(b)
            if rng.random() < 0.35:
                out.append(cur)
                cur = []
        if cur:
            out.append(cur)
        return out

    def facts(ts, goal=False):
        f = []
        for t in ts:
            if not goal:
                f.append(f"(on-table {t[0]})")
            elif len(t) > 1 or rng.random() < 0.5:
                f.append(f"(on-table {t[0]})")
            f += [f"(on {t[i + 1]} {t[i]})" for i in range(len(t) - 1)]
            if not goal:
                f.append(f"(clear {t[-1]})")
        return f

    init = facts(towers()) + ["(arm-empty)"]
    return _problem(f"blocks-{n}", "blocks-f", {"block": names}, init, facts(towers(), goal=True))


def logistics(n: int, rng: random.Random) -> str:
    cities = [f"city{i}" for i in range(1, 2 + n)]
    airports = [f"apt{i}" for i in range(1, len(cities) + 1)]
    streets = [f"str{i}-{j}" for i in range(1, len(cities) + 1) for j in (1, 2)]
    trucks = [f"truck{i}" for i in range(1, len(cities) + 1)]
    planes = [f"plane{i}" for i in range(1, 1 + (n + 1) // 2)]
    packages = [f"pkg{i}" for i in range(1, 2 + 2 * n)]
    places_of = {c: [airports[i], *[s for s in streets if s.startswith(f"str{i + 1}-")]] for i, c in enumerate(cities)}
    init = []
    for c, ps in places_of.items():
        init += [f"(in-city {p} {c})" for p in ps]
    for i, t in enumerate(trucks):
        init.append(f"(at {t} {rng.choice(places_of[cities[i]])})")
    for a in planes:
        init.append(f"(at {a} {rng.choice(airports)})")
    places = airports + streets
    goal = []
    for p in packages:
        src, dst = rng.sample(places, 2)
        init.append(f"(at {p} {src})")
        goal.append(f"(at {p} {dst})")
    objs = {"city": cities, "airport": airports, "street": streets, "truck": trucks, "plane": planes, "package": packages}
    return _problem(f"logistics-{n}", "logistics-f", objs, init, goal)


def zeno(n: int, rng: random.Random) -> str:
    cities = [f"c{i}" for i in range(1, 3 + n)]
    people = [f"per{i}" for i in range(1, 2 + 2 * n)]
    planes = [f"plane{i}" for i in range(1, 1 + (n + 1) // 2)]
    levels = [f"fl{i}" for i in range(4)]
    init = [f"(next {levels[i]} {levels[i + 1]})" for i in range(len(levels) - 1)]
    for a in planes:
        init += [f"(at {a} {rng.choice(cities)})", f"(fuel {a} {rng.choice(levels)})"]
    goal = []
    for p in people:
        src, dst = rng.sample(cities, 2)
        init.append(f"(at {p} {src})")
        goal.append(f"(at {p} {dst})")
    goal.append(f"(at {planes[0]} {cities[0]})")
    return _problem(f"zeno-{n}", "zeno-f", {"city": cities, "person": people, "aircraft": planes, "flevel": levels}, init, goal)


def _lift(n: int, rng: random.Random, domain: str, name: str) -> str:
    floors = [f"f{i}" for i in range(3 + 2 * n)]
    people = [f"p{i}" for i in range(1, 2 + 2 * n)]
    init = [f"(above {floors[i]} {floors[j]})" for i in range(len(floors)) for j in range(i + 1, len(floors))]
    init.append(f"(lift-at {floors[0]})")
    for p in people:
        a, b = rng.sample(floors, 2)
        init += [f"(origin {p} {a})", f"(destin {p} {b})"]
    return _problem(f"{name}-{n}", domain, {"floor": floors, "passenger": people}, init, [f"(served {p})" for p in people])


def miconic(n: int, rng: random.Random) -> str:
    return _lift(n, rng, "miconic-f", "miconic")


def elevator_ce(n: int, rng: random.Random) -> str:
    return _lift(n, rng, "elevator-ce-f", "elevator-ce")


def delivery_adl(n: int, rng: random.Random) -> str:
    spots = ["depot"] + [f"s{i}" for i in range(1, 4 + n)]
    couriers = [f"cour{i}" for i in range(1, 3)]
    bags = [f"bag{i}" for i in range(1, 3)]
    items = [f"it{i}" for i in range(1, 3 + 2 * n)]
    init = [f"(link {spots[i]} {spots[i + 1]})" for i in range(len(spots) - 1)] + [f"(link {spots[-1]} depot)"]
    init += ["(padded bag2)"]
    for c, b in zip(couriers, bags):
        init += [f"(at {c} {rng.choice(spots)})", f"(carries {c} {b})"]
    goal = []
    for k, i in enumerate(items):
        src, dst = rng.sample(spots, 2)
        init.append(f"(at {i} {src})")
        if k % 3 == 0:
            init.append(f"(fragile {i})")
        goal.append(f"(at {i} {dst})")
    return _problem(f"delivery-adl-{n}", "delivery-adl-f", {"spot": [s for s in spots if s != "depot"], "courier": couriers,
                                                            "bag": bags, "item": items}, init, goal)


def grid_axioms(n: int, rng: random.Random) -> str:
    k = 4 + 2 * n
    nodes = [f"n{i}" for i in range(k)]
    init = ["(source n0)"]
    lines = [(nodes[i], nodes[i + 1]) for i in range(k - 1)]
    lines += [(nodes[i], nodes[i + 2]) for i in range(0, k - 2, 3)]
    for a, b in lines:
        init += [f"(line {a} {b})", f"(line {b} {a})", f"(closed {a} {b})", f"(road {a} {b})", f"(road {b} {a})"]
    techs = [f"t{i}" for i in range(1, 2 + n // 2)]
    init += [f"(tech-at {t} {rng.choice(nodes)})" for t in techs]
    broken = rng.sample(nodes[1:], 1 + n)
    init += [f"(broken {b})" for b in broken]
    goal = [f"(repaired {b})" for b in broken] + [f"(powered {x})" for x in nodes]
    return _problem(f"grid-axioms-{n}", "grid-axioms-f", {"node": nodes, "tech": techs}, init, goal)


def transport_costs(n: int, rng: random.Random) -> str:
    k = 5 + 2 * n
    sites = [f"site{i}" for i in range(k)]
    edges = {(i, i + 1) for i in range(k - 1)} | {tuple(sorted(rng.sample(range(k), 2))) for _ in range(k)}
    init = []
    for i, j in sorted(edges):
        if i == j:
            continue
        d = rng.randint(5, 40)
        init += [f"(road {sites[i]} {sites[j]})", f"(road {sites[j]} {sites[i]})",
                 f"(= (length {sites[i]} {sites[j]}) {d})", f"(= (length {sites[j]} {sites[i]}) {d})"]
    levels = ["cap0", "cap1", "cap2", "cap3"]
    init += [f"(less {levels[i]} {levels[i + 1]})" for i in range(3)]
    vehicles = [f"truck{i}" for i in range(1, 2 + n // 2)]
    for v in vehicles:
        init += [f"(at {v} {rng.choice(sites)})", f"(cap {v} {rng.choice(levels[2:])})"]
    packages = [f"pack{i}" for i in range(1, 3 + 2 * n)]
    goal = []
    for p in packages:
        a, b = rng.sample(sites, 2)
        init.append(f"(at {p} {a})")
        goal.append(f"(at {p} {b})")
    init.append("(= (total-cost) 0)")
    return _problem(f"transport-costs-{n}", "transport-costs-f",
                    {"site": sites, "vehicle": vehicles, "package": packages, "level": levels}, init, goal, metric=True)


def parking(n: int, rng: random.Random) -> str:
    curbs = [f"curb{i}" for i in range(3 + n)]
    cars = [f"car{i}" for i in range(2 * len(curbs) - 2)]

    def layout():
        order = cars[:]
        rng.shuffle(order)
        slots = [[] for _ in curbs]
        for c in order:
            free = [i for i, s in enumerate(slots) if len(s) < 2]
            slots[rng.choice(free)].append(c)
        return slots

    init = []
    for k, s in zip(curbs, layout()):
        if not s:
            init.append(f"(curb-clear {k})")
            continue
        init += [f"(at-curb {s[0]})", f"(at-curb-num {s[0]} {k})"]
        if len(s) == 2:
            init += [f"(behind {s[1]} {s[0]})", f"(car-clear {s[1]})"]
        else:
            init.append(f"(car-clear {s[0]})")
    goal = []
    for k, s in zip(curbs, layout()):
        if s:
            goal.append(f"(at-curb-num {s[0]} {k})")
            if len(s) == 2:
                goal.append(f"(behind {s[1]} {s[0]})")
    return _problem(f"parking-{n}", "parking-f", {"curb": curbs, "car": cars}, init, goal)


def snacks(n: int, rng: random.Random) -> str:
    kids = [f"kid{i}" for i in range(1, 3 + 2 * n)]
    tables = [f"table{i}" for i in range(1, 4)]
    trays = [f"tray{i}" for i in range(1, 2 + n // 2)]
    m = len(kids)
    breads = [f"bread{i}" for i in range(1, m + 1)]
    fillings = [f"fill{i}" for i in range(1, m + 1)]
    sandwiches = [f"sw{i}" for i in range(1, m + 2)]
    allergic = set(rng.sample(kids, (m + 1) // 3))
    init = [f"(bread-at {b})" for b in breads] + [f"(filling-at {f})" for f in fillings]
    init += [f"(gf-bread {b})" for b in breads[: len(allergic)]] + [f"(gf-filling {f})" for f in fillings[-len(allergic):]] if allergic else []
    init += [f"(free {s})" for s in sandwiches] + [f"(tray-at {r} kitchen)" for r in trays]
    for k in kids:
        init.append(f"(waiting {k} {rng.choice(tables)})")
        if k in allergic:
            init.append(f"(allergic {k})")
    return _problem(f"snacks-{n}", "snacks-f", {"child": kids, "table": tables, "tray": trays, "bread": breads,
                                                "filling": fillings, "sandwich": sandwiches}, init, [f"(served {k})" for k in kids])


def tiles(n: int, rng: random.Random) -> str:
    rows, cols = 1 + n, 2
    cell = [[f"c{r}-{c}" for c in range(cols)] for r in range(rows + 1)]  # row 0: where robots start
    init = []
    for r in range(rows):
        for c in range(cols):
            init.append(f"(up {cell[r + 1][c]} {cell[r][c]})")
    for r in range(rows + 1):
        for c in range(cols - 1):
            init.append(f"(right {cell[r][c]} {cell[r][c + 1]})")
    robots = [f"rob{i}" for i in range(1, 3)]
    colours = ["white", "black"]
    starts = rng.sample(range(cols), len(robots)) if cols >= len(robots) else list(range(len(robots)))
    taken = set()
    for rb, c in zip(robots, starts):
        init += [f"(robot-at {rb} {cell[0][c]})", f"(holds {rb} {rng.choice(colours)})"]
        taken.add(cell[0][c])
    init += [f"(clear {x})" for row in cell for x in row if x not in taken]
    init += [f"(available {k})" for k in colours] + ["(= (total-cost) 0)"]
    goal = [f"(painted {cell[r][c]} {colours[(r + c) % 2]})" for r in range(1, rows + 1) for c in range(cols)]
    return _problem(f"tiles-{n}", "tiles-f", {"robot": robots, "cell": [x for row in cell for x in row], "colour": colours},
                    init, goal, metric=True)


#: E05 vocabulary -> the composite-style domain's
_E05_WORDS = {
    "beam_at_storage": "stored", "beam_assembled": "placed", "joint": "link", "clamped_joint": "clamped-link",
    "joint_needs_clamp": "link-needs", "beam_needs_gripper": "member-needs", "gripper_of_type": "hand-kind",
    "clamp_of_type": "jaw-kind", "gripper_at_storage": "hand-home", "robot_empty": "arm-free", "clamp_at_storage": "jaw-home",
    "method_clamped": "fix-by-clamps", "method_screwed": "fix-by-screws", "method_ground": "fix-on-ground",
}
_E05_TYPES = {"element": "member", "gripper": "hand", "gripper_type": "handkind", "clamp": "jaw", "clamp_type": "jawkind"}
BOXES = ("Left", "Mid", "Right")


def assembly_composite(n: int, rng: random.Random) -> str:
    """The CantiBox box ``BOXES[n - 1]``'s E05 task (robarch's generator) in
    the composite-style vocabulary: same objects, facts and goal."""
    root = HERE.parents[1]
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    from robarch.design import load_design
    from robarch.generate import generate
    from robarch.pddl import parse_domain, parse_problem

    box = BOXES[(n - 1) % len(BOXES)]
    files = generate(load_design(root / "fixtures" / "designs" / f"CantiBox{box}.json"), "E05")
    p = parse_problem(files.problem, domain=parse_domain(files.domain))
    objs: dict[str, list[str]] = {}
    for o in p.objects:
        objs.setdefault(_E05_TYPES[o.types[0]], []).append(o.name)
    init = [f"({_E05_WORDS[a.predicate]}{''.join(' ' + x for x in a.args)})" for a in p.init]
    goal = [f"({_E05_WORDS[a.predicate]}{''.join(' ' + x for x in a.args)})" for a in _conjuncts(p.goal)]
    return _problem(f"assembly-composite-{box.lower()}", "assembly-composite", objs, init, goal)


def _conjuncts(f):
    from robarch.pddl.ast import And

    if isinstance(f, And):
        return [x for part in f.parts for x in _conjuncts(part)]
    return [f]


#: family folder -> problem generator (size, rng) -> problem text
FAMILIES = {
    "gripper": gripper,
    "blocks": blocks,
    "logistics": logistics,
    "zeno": zeno,
    "miconic": miconic,
    "elevator-ce": elevator_ce,
    "delivery-adl": delivery_adl,
    "grid-axioms": grid_axioms,
    "transport-costs": transport_costs,
    "parking": parking,
    "snacks": snacks,
    "tiles": tiles,
    "assembly-composite": assembly_composite,
}


def instances(out: Path, *, families=None, sizes=(1, 2, 3), seed: int = 0) -> list[tuple[str, int, Path, Path]]:
    """Write the problems; (family, size, domain path, problem path) for each."""
    rows = []
    for fam in families or FAMILIES:
        folder = out / fam
        folder.mkdir(parents=True, exist_ok=True)
        dom = folder / "domain.pddl"
        dom.write_text((HERE / fam / "domain.pddl").read_text())
        for n in sizes:
            rng = random.Random(f"{fam}/{n}/{seed}")
            p = folder / f"p{n:02d}.pddl"
            p.write_text(FAMILIES[fam](n, rng))
            rows.append((fam, n, dom, p))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--sizes", default="1,2,3")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    fams = args.families.split(",")
    unknown = [f for f in fams if f not in FAMILIES]
    if unknown:
        print(f"unknown families: {', '.join(unknown)}; expected some of {', '.join(FAMILIES)}", file=sys.stderr)
        return 2
    for fam, n, d, p in instances(args.out, families=fams, sizes=[int(x) for x in args.sizes.split(",")], seed=args.seed):
        print(f"{fam} {n}: {p}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
