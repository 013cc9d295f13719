; problem of fuzz/fuzz_pddl_problem.cpp's domain: a goal forall over 4 variables
(define (problem x) (:domain fuzzworld)
  (:objects o0 o1 o2 o3 o4 o5 o6 o7 o8 o9 o10 o11 o12 o13 o14 o15 o16 o17 o18 o19 o20 o21 o22 o23 o24
            o25 o26 o27 o28 o29 o30 o31 o32 o33 o34 o35 o36 o37 o38 o39 o40 o41 o42 o43 o44 o45 o46 o47 o48 o49 - place)
  (:init)
  (:goal (forall (?a ?b ?c ?d ?e - place) (or (= ?a ?b) (not (connected ?c ?d))))))
