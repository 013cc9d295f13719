#!/usr/bin/env python3
"""Generates the `containers` family of task_bench (issue 24).

Trucks carry packages between locations; `drive` moves every package inside
the truck with it through a universally quantified conditional effect
(forall ... when), the construct the held-out ADL domain stresses. Four
dialects of the same domain:

  typed-neg      :typing, "not in any truck" as (not (carried ?p))
  typed-pos      :typing, the same as a positive fact (loose ?p)
  untyped-neg    no types: unary static predicates, which the grounder must
                 compile away, also inside the effect condition
  untyped-pos    both of the above

Writes DOMAIN files, problems and an instances.tsv in the layout of
../shared/benchmarks/ipc, so that `task_bench --ipc OUT` runs the family.
Deterministic: the seed is part of each problem's name.
"""
import argparse
import os
import random

# (packages, locations, trucks): 10 to 200 objects, several locations.
SIZES = [(10, 4, 2), (25, 5, 2), (50, 6, 3), (75, 8, 3), (100, 8, 4), (150, 10, 4), (200, 10, 5)]
DIALECTS = ["typed-neg", "typed-pos", "untyped-neg", "untyped-pos"]


def domain_text(dialect):
    typed = dialect.startswith("typed")
    neg = dialect.endswith("neg")
    req = [":strips", ":conditional-effects"]
    req += [":typing"] if typed else []
    req += [":negative-preconditions"] if neg else []

    def v(name, typ):
        return f"?{name} - {typ}" if typed else f"?{name}"

    def is_a(name, typ):
        return "" if typed else f" ({typ} ?{name})"

    loose_pre = "(not (carried ?p))" if neg else "(loose ?p)"
    load_eff = "(carried ?p)" if neg else "(not (loose ?p))"
    unload_eff = "(not (carried ?p))" if neg else "(loose ?p)"
    preds = [f"(at {v('x', 'thing')} {v('l', 'location')})", f"(in {v('p', 'package')} {v('t', 'truck')})",
             f"(road {v('a', 'location')} {v('b', 'location')})",
             f"({'carried' if neg else 'loose'} {v('p', 'package')})"]
    if not typed:
        preds += ["(package ?p)", "(truck ?t)", "(location ?l)"]
    types = "  (:types package truck - thing location)\n" if typed else ""
    return f"""(define (domain containers)
  (:requirements {' '.join(req)})
{types}  (:predicates {' '.join(preds)})
  (:action load
    :parameters ({v('p', 'package')} {v('t', 'truck')} {v('l', 'location')})
    :precondition (and{is_a('p', 'package')}{is_a('t', 'truck')}{is_a('l', 'location')}
                       (at ?t ?l) (at ?p ?l) {loose_pre})
    :effect (and (in ?p ?t) {load_eff}))
  (:action unload
    :parameters ({v('p', 'package')} {v('t', 'truck')} {v('l', 'location')})
    :precondition (and{is_a('p', 'package')}{is_a('t', 'truck')}{is_a('l', 'location')} (at ?t ?l) (in ?p ?t))
    :effect (and (not (in ?p ?t)) {unload_eff}))
  (:action drive
    :parameters ({v('t', 'truck')} {v('from', 'location')} {v('to', 'location')})
    :precondition (and{is_a('t', 'truck')}{is_a('from', 'location')}{is_a('to', 'location')}
                       (at ?t ?from) (road ?from ?to))
    :effect (and (at ?t ?to) (not (at ?t ?from))
                 (forall ({v('p', 'package')})
                   (when (and{is_a('p', 'package')} (in ?p ?t))
                         (and (at ?p ?to) (not (at ?p ?from))))))))
"""


def roads(n_loc, rng):
    """A ring with random chords: connected, not complete."""
    edges = {(i, (i + 1) % n_loc) for i in range(n_loc)}
    for _ in range(n_loc // 2):
        a, b = rng.sample(range(n_loc), 2)
        edges.add((a, b))
    return sorted(edges | {(b, a) for a, b in edges})


def problem_text(dialect, n_pkg, n_loc, n_truck, seed):
    typed = dialect.startswith("typed")
    neg = dialect.endswith("neg")
    rng = random.Random(seed)
    pkgs = [f"p{i}" for i in range(n_pkg)]
    trucks = [f"t{i}" for i in range(n_truck)]
    locs = [f"l{i}" for i in range(n_loc)]
    if typed:
        objects = f"{' '.join(pkgs)} - package {' '.join(trucks)} - truck {' '.join(locs)} - location"
    else:
        objects = " ".join(pkgs + trucks + locs)
    init = [f"(road {locs[a]} {locs[b]})" for a, b in roads(n_loc, rng)]
    init += [f"(at {t} {rng.choice(locs)})" for t in trucks]
    goal = []
    for p in pkgs:
        start = rng.randrange(n_loc)
        dest = (start + rng.randrange(1, n_loc)) % n_loc
        init.append(f"(at {p} {locs[start]})")
        goal.append(f"(at {p} {locs[dest]})")
        if not neg:
            init.append(f"(loose {p})")
    if not typed:
        init += [f"(package {p})" for p in pkgs] + [f"(truck {t})" for t in trucks]
        init += [f"(location {l})" for l in locs]
    # Some packages must also end up out of every truck (a negative goal in one dialect).
    for p in pkgs[: n_pkg // 4]:
        goal.append(f"(not (carried {p}))" if neg else f"(loose {p})")
    name = f"containers-{n_pkg}-{n_loc}-{n_truck}-s{seed}"
    return name, f"""(define (problem {name})
  (:domain containers)
  (:objects {objects})
  (:init {' '.join(init)})
  (:goal (and {' '.join(goal)})))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="folder to write (created)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rows = ["# dir\tdomain\tproblem"]
    for dialect in DIALECTS:
        folder = os.path.join(args.out, dialect)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "domain.pddl"), "w") as f:
            f.write(domain_text(dialect))
        for n_pkg, n_loc, n_truck in SIZES:
            name, text = problem_text(dialect, n_pkg, n_loc, n_truck, args.seed)
            with open(os.path.join(folder, name + ".pddl"), "w") as f:
                f.write(text)
            rows.append(f"{dialect}\tdomain.pddl\t{name}.pddl")
    with open(os.path.join(args.out, "instances.tsv"), "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
