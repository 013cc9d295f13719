; A mobile manipulator: a wheeled base that drives between base poses, an arm
; that is tucked for driving and extended to manipulate, and a parallel gripper.
; The four action kinds of the paper: move the base, move the arm, pick, place;
; and Stilman's NAMO primitives, push and pull an object over the floor.
; Costs are efforts (seconds of execution): the TAMP engine replaces the static
; cost functions by the durations of the planned trajectories.
(define (domain mobile-manipulator)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions :universal-preconditions
                 :conditional-effects :action-costs)
  (:types
    base-pose place - object      ; where the base can stand / where an object can rest
    arm-conf - object             ; named arm configurations
    item - object                 ; movable objects
    surface - object)             ; a table top or a region objects rest on
  (:constants tucked extended - arm-conf)
  (:predicates
    (robot-at ?b - base-pose)
    (arm-at ?c - arm-conf)
    (hand-empty)
    (holding ?o - item)
    (item-at ?o - item ?p - place)
    (place-free ?p - place)
    (reachable ?p - place ?b - base-pose)     ; the arm reaches ?p from ?b (IK found)
    (occludes ?q - place ?p - place)          ; an item at ?q blocks every grasp at ?p
    (in-region ?p - place ?s - surface)       ; place ?p lies on surface ?s
    (on ?o - item ?s - surface)               ; ?o rests on ?s (a goal fluent)
    (slide-line ?o - item ?p ?q - place ?b ?c - base-pose))  ; pushing or pulling ?o from ?p to ?q takes the base from ?b to ?c
  (:functions
    (total-cost) - number
    (drive-cost ?from ?to - base-pose) - number
    (arm-cost ?from ?to - arm-conf) - number
    (grasp-cost ?p - place) - number
    (release-cost ?p - place) - number
    (slide-cost ?p ?q - place) - number)

  (:action move-base
    :parameters (?from ?to - base-pose)
    :precondition (and (robot-at ?from) (arm-at tucked))
    :effect (and (not (robot-at ?from)) (robot-at ?to)
                 (increase (total-cost) (drive-cost ?from ?to))))

  (:action move-arm
    :parameters (?from ?to - arm-conf)
    :precondition (and (arm-at ?from) (not (arm-at ?to)))
    :effect (and (not (arm-at ?from)) (arm-at ?to)
                 (increase (total-cost) (arm-cost ?from ?to))))

  (:action pick
    :parameters (?o - item ?p - place ?b - base-pose)
    :precondition (and (robot-at ?b) (arm-at extended) (hand-empty) (item-at ?o ?p) (reachable ?p ?b)
                       (not (exists (?x - item ?q - place) (and (item-at ?x ?q) (occludes ?q ?p)))))
    :effect (and (not (item-at ?o ?p)) (not (hand-empty)) (holding ?o) (place-free ?p)
                 (forall (?s - surface) (not (on ?o ?s)))
                 (increase (total-cost) (grasp-cost ?p))))

  (:action place
    :parameters (?o - item ?p - place ?b - base-pose)
    :precondition (and (robot-at ?b) (arm-at extended) (holding ?o) (place-free ?p) (reachable ?p ?b))
    :effect (and (item-at ?o ?p) (not (place-free ?p)) (hand-empty) (not (holding ?o))
                 (forall (?s - surface) (when (in-region ?p ?s) (on ?o ?s)))
                 (increase (total-cost) (release-cost ?p))))

  ; The robot behind ?o drives forward with it (push), or in front of it backs
  ; away with it in tow (pull). The engine moves objects out of the way of a
  ; motion this way (its skills find the line and the distance); it declares no
  ; slide lines to the task planner yet, so no root plan slides an object to a goal.
  (:action push
    :parameters (?o - item ?p ?q - place ?b ?c - base-pose)
    :precondition (and (robot-at ?b) (arm-at tucked) (hand-empty) (item-at ?o ?p) (place-free ?q) (slide-line ?o ?p ?q ?b ?c))
    :effect (and (not (item-at ?o ?p)) (place-free ?p) (item-at ?o ?q) (not (place-free ?q))
                 (not (robot-at ?b)) (robot-at ?c)
                 (increase (total-cost) (slide-cost ?p ?q))))

  (:action pull
    :parameters (?o - item ?p ?q - place ?b ?c - base-pose)
    :precondition (and (robot-at ?b) (arm-at tucked) (hand-empty) (item-at ?o ?p) (place-free ?q) (slide-line ?o ?p ?q ?b ?c))
    :effect (and (not (item-at ?o ?p)) (place-free ?p) (item-at ?o ?q) (not (place-free ?q))
                 (not (robot-at ?b)) (robot-at ?c)
                 (increase (total-cost) (slide-cost ?p ?q)))))
