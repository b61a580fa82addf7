from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.symmetry import find_symmetries, retrace

DATA = Path(__file__).parent / "data"
PDDL = Path(__file__).parents[1] / "pddl" / "data"


def _load(folder, d, p):
    dom = parse_domain_file(folder / d)
    prob = parse_problem_file(folder / p, domain=dom)
    return dom, prob, ground(dom, prob)


@pytest.fixture(scope="module")
def gripper():
    return _load(DATA, "gripper_domain.pddl", "gripper_problem.pddl")


def test_interchangeable_objects_are_found(gripper):
    _, _, t = gripper
    sym = find_symmetries(t)
    assert sym.classes == (("b1", "b2", "b3", "b4"), ("left", "right"))
    assert sym.order == 24 * 2


def test_a_goal_that_names_an_object_breaks_its_symmetry(gripper):
    d, _, _ = gripper
    text = (DATA / "gripper_problem.pddl").read_text().replace("(at b4 roomb)", "(at b4 rooma)")
    from robarch.pddl import parse_problem

    t = ground(d, parse_problem(text, "p.pddl", domain=d))
    assert find_symmetries(t).classes == (("b1", "b2", "b3"), ("left", "right"))


def test_objects_of_different_static_types_are_not_symmetric():
    # the E05 clamp problem: two CL3 and two CL3M clamps; a CL3 never swaps with a CL3M
    _, _, t = _load(PDDL, "clamps_domain.pddl", "cantibox_left_e05.pddl")
    classes = find_symmetries(t).classes
    clamps = [cl for cl in classes if any(x.startswith("c") for x in cl)]
    assert clamps and all(len(cl) == 2 for cl in clamps)
    types = {f for f in t.static if f[0] == "clamp_of_type"}
    for cl in clamps:
        assert len({next(ty for (_, (c, ty)) in types if c == x) for x in cl}) == 1


def test_canonical_form_is_the_same_on_a_whole_orbit(gripper):
    _, _, t = gripper
    c = Compiled(t)
    sym = find_symmetries(t, c)
    s = c.init
    for o in c.applicable(s):
        if t.operators[o].name == "pick":
            s1 = c.apply(s, o)
            images = {p(s1) for p in sym.elements} | {s1}
            assert len(images) > 1
            assert {sym.canon(x) for x in images} == {sym.canon(s1)}
            break
    else:
        raise AssertionError("no pick applicable")


def test_optimal_search_with_symmetry_expands_fewer_states_for_the_same_cost(gripper):
    d, p, t = gripper
    plain = solve(t, optimal=True, symmetry=False)
    reduced = solve(t, optimal=True)
    assert plain.status is reduced.status is Status.SOLVED_OPTIMALLY
    assert reduced.plan.cost == plain.plan.cost
    assert reduced.statistics.expanded < plain.statistics.expanded / 2
    assert "symmetry(48)" in reduced.configuration
    assert validate_plan((d, p), reduced.plan).valid


def test_retrace_rejects_a_path_that_leaves_the_orbits(gripper):
    _, _, t = gripper
    c = Compiled(t)
    sym = find_symmetries(t, c)
    with pytest.raises(AssertionError):
        retrace(c, sym, [sym.canon(c.init), sym.canon(c.init) ^ 1])


_ROUTES_DOMAIN = """
(define (domain gripper-routes)
  (:requirements :strips :typing :action-costs)
  (:types room ball hand route)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?h - hand) (carry ?b - ball ?h - hand)
               (route ?p - route ?from ?to - room))
  (:functions (total-cost))
  (:action move :parameters (?from ?to - room ?p - route)
    :precondition (and (at-robby ?from) (route ?p ?from ?to))
    :effect (and (at-robby ?to) (not (at-robby ?from)) (increase (total-cost) 3)))
  (:action pick :parameters (?b - ball ?r - room ?h - hand)
    :precondition (and (at ?b ?r) (at-robby ?r) (free ?h))
    :effect (and (carry ?b ?h) (not (at ?b ?r)) (not (free ?h)) (increase (total-cost) 1)))
  (:action drop :parameters (?b - ball ?r - room ?h - hand)
    :precondition (and (carry ?b ?h) (at-robby ?r))
    :effect (and (at ?b ?r) (free ?h) (not (carry ?b ?h)) (increase (total-cost) 2))))
"""


def _routes_task(pairs: int, rooms: int = 2):
    """Gripper with ``pairs`` duplicated routes between each two rooms (like two trajectories sampled for one
    motion): routes are interchangeable but only ever operator arguments."""
    from robarch.pddl import parse_domain, parse_problem

    d = parse_domain(_ROUTES_DOMAIN, "routes.pddl")
    names = [f"room{i}" for i in range(rooms)]
    routes, facts = [], []
    for i in range(rooms):
        for j in range(rooms):
            if i != j:
                for k in range(pairs):
                    p = f"a{i}x{j}x{k}"  # named to sort before the balls: their swaps are tried first
                    routes.append(p)
                    facts.append(f"(route {p} {names[i]} {names[j]})")
    text = f"""(define (problem routes) (:domain gripper-routes)
      (:objects {' '.join(names)} - room b1 b2 b3 b4 - ball left right - hand {' '.join(routes)} - route)
      (:init (at-robby room0) (free left) (free right) (at b1 room0) (at b2 room0) (at b3 room0) (at b4 room0)
             {' '.join(facts)} (= (total-cost) 0))
      (:goal (and (at b1 room1) (at b2 room1) (at b3 room1) (at b4 room1)))
      (:metric minimize (total-cost)))"""
    return ground(d, parse_problem(text, "routes_p.pddl", domain=d))


def test_objects_that_move_no_state_fact_stay_out_of_the_group():
    # 2 routes per direction: the route pairs are symmetric but permute operators only; with them the group
    # would have 24 * 2 * 2 * 2 = 192 elements that canonicalise no state differently
    t = _routes_task(2)
    sym = find_symmetries(t)
    assert ("a0x1x0", "a0x1x1") in sym.classes and ("a1x0x0", "a1x0x1") in sym.classes
    assert sym.group == (("b1", "b2", "b3", "b4"), ("left", "right"))
    assert sym.order == 48


def test_many_interchangeable_routes_do_not_lose_the_group():
    # 12 routes each way: 2 * 12! permutations of routes alone, far past max_group; before, this gave no group at all
    t = _routes_task(12)
    sym = find_symmetries(t)
    assert sym.group == (("b1", "b2", "b3", "b4"), ("left", "right")) and sym.order == 48
    assert len(sym.classes) == 4


def test_colour_refinement_leaves_few_candidate_swaps():
    # 4 rooms in a ring of distinct routes: no two routes are swappable (each links its own pair of rooms),
    # so colour refinement tells them apart and a budget of a handful of full checks still finds the group
    t = _routes_task(1, rooms=4)
    sym = find_symmetries(t, max_checks=12)
    assert sym.group and ("b1", "b2", "b3", "b4") in sym.group and ("left", "right") in sym.group


def test_the_group_keeps_within_max_group():
    t = _routes_task(1)
    sym = find_symmetries(t, max_group=30)
    # 4! * 2 = 48 > 30: the balls' class (moving the most facts) alone, 24 elements
    assert sym.group == (("b1", "b2", "b3", "b4"),) and sym.order == 24
    plan = solve(t, optimal=True)
    assert plan.status is Status.SOLVED_OPTIMALLY
