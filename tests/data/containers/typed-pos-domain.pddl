(define (domain containers)
  (:requirements :strips :conditional-effects :typing)
  (:types package truck - thing location)
  (:predicates (at ?x - thing ?l - location) (in ?p - package ?t - truck) (road ?a - location ?b - location) (loose ?p - package))
  (:action load
    :parameters (?p - package ?t - truck ?l - location)
    :precondition (and
                       (at ?t ?l) (at ?p ?l) (loose ?p))
    :effect (and (in ?p ?t) (not (loose ?p))))
  (:action unload
    :parameters (?p - package ?t - truck ?l - location)
    :precondition (and (at ?t ?l) (in ?p ?t))
    :effect (and (not (in ?p ?t)) (loose ?p)))
  (:action drive
    :parameters (?t - truck ?from - location ?to - location)
    :precondition (and
                       (at ?t ?from) (road ?from ?to))
    :effect (and (at ?t ?to) (not (at ?t ?from))
                 (forall (?p - package)
                   (when (and (in ?p ?t))
                         (and (at ?p ?to) (not (at ?p ?from))))))))
