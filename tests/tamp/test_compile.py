"""Collision facts folded into a grounded task (robarch.tamp.compile)."""

from dataclasses import replace

import pytest

from robarch.generate import generate
from robarch.pddl import Grounder, parse_domain, parse_problem
from robarch.pddl.ast import Atom, Not, TypedName
from robarch.search import solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.tamp.compile import CollisionFolder, guards_of, strip_guards

TESTS = {"traj_collides_beam", "traj_collides_clamp"}


def _walk_preds(f, out):
    if isinstance(f, Atom):
        out.add(f.predicate)
    for attr in ("part", "parts"):
        v = getattr(f, attr, None)
        if isinstance(v, tuple):
            for x in v:
                _walk_preds(x, out)
        elif v is not None:
            _walk_preds(v, out)
    return out


@pytest.fixture
def e04(blocked_design):
    f = generate(blocked_design, "E04")
    d = parse_domain(f.domain)
    p = parse_problem(f.problem, domain=d)
    # one trajectory per beam, as the samplers would certify them
    trajs = {"b0": "t1", "b1": "t2", "top": "t3", "under": "t4"}
    p = replace(p, objects=p.objects + tuple(TypedName(t, ("trajectory",)) for t in trajs.values()))
    facts = [("traj", (t,)) for t in trajs.values()] + [("assembly_traj", (b, "pg1500", t)) for b, t in trajs.items()]
    return d, p, facts


def test_strip_guards_removes_exactly_the_collision_guards(e04):
    d, _, _ = e04
    s = strip_guards(d, TESTS)
    assert s is not None
    guards = guards_of(d, TESTS)
    assert guards  # the motion actions have guards
    for a, b in zip(d.actions, s.actions):
        assert bool(TESTS & _walk_preds(a.precondition, set())) == (a.name in guards)
        assert not TESTS & _walk_preds(b.precondition, set())
        assert len(b.precondition.parts) == len(a.precondition.parts) - len(guards.get(a.name, ()))
    # a test predicate outside a recognised guard: nothing is stripped
    a0 = d.actions[0]
    odd = replace(a0, precondition=replace(a0.precondition, parts=a0.precondition.parts + (Not(Atom("traj_collides_beam", ("?traj", "?beam"))),)))
    assert strip_guards(replace(d, actions=(odd,) + d.actions[1:]), TESTS) is None


def test_folded_collision_forces_the_same_plans_as_grounding_it(e04):
    d, p, facts = e04
    coll = [("traj_collides_beam", ("t4", "top"))]  # under's motion hits top
    full = Grounder(d, p).ground(facts + coll)
    folded = CollisionFolder(Grounder(strip_guards(d, TESTS), p).ground(facts), d, guards_of(d, TESTS)).apply(coll)
    for task in (full, folded):
        res = solve(task)
        order = [a.args[0] for a in res.plan.actions if a.name == "assemble_beam"]
        assert order.index("under") < order.index("top")
        assert validate_plan(full, res.plan).valid and validate_plan(folded, res.plan).valid
    # the complement fact: positive, so the delete relaxation sees the dead end
    ops = [o for o in folded.operators if o.name == "assemble_beam" and o.args[0] == "under"]
    assert len(ops) == 1
    names = [folded.facts[i] for i in ops[0].pre]
    assert "(not-beam_assembled top)" in names
    assert "(beam_assembled top)" in [folded.facts[i] for i in ops[0].pre_neg]


def test_complement_facts_track_their_atoms_on_every_step(e04):
    d, p, facts = e04
    coll = [("traj_collides_beam", ("t4", "top")), ("traj_collides_beam", ("t3", "b1"))]
    task = CollisionFolder(Grounder(strip_guards(d, TESTS), p).ground(facts), d, guards_of(d, TESTS)).apply(coll)
    comp = {i: task.atoms.index((pred[4:], args)) for i, (pred, args) in enumerate(task.atoms) if pred.startswith("not-")}
    assert len(comp) == 2
    c = Compiled(task)
    # breadth-first over every reachable state: F xor not-F everywhere
    seen, frontier = {c.init}, [c.init]
    while frontier:
        s = frontier.pop()
        for n, f in comp.items():
            assert bool(s >> n & 1) != bool(s >> f & 1)
        for o in c.applicable(s):
            t = (s & c.keep_mask[o]) | c.add_mask[o]
            if t not in seen:
                seen.add(t)
                frontier.append(t)
    assert len(seen) > 4
    # t3 (top) hits b1, which every plan builds before top: no plan at all
    assert not solve(task).plan
