; The can is on the table behind two cups that block every side grasp; the
; robot must drive to the table, move the cups aside, then bring the can to
; the counter.
(define (problem fetch-can)
  (:domain mobile-manipulator)
  (:objects
    home table-front counter-front - base-pose
    t-can t-cup1 t-cup2 t-side1 t-side2 c-spot - place
    can cup1 cup2 - item)
  (:init
    (robot-at home) (arm-at tucked) (hand-empty)
    (item-at can t-can) (item-at cup1 t-cup1) (item-at cup2 t-cup2)
    (place-free t-side1) (place-free t-side2) (place-free c-spot)
    (occludes t-cup1 t-can) (occludes t-cup2 t-can)
    (reachable t-can table-front) (reachable t-cup1 table-front) (reachable t-cup2 table-front)
    (reachable t-side1 table-front) (reachable t-side2 table-front) (reachable c-spot counter-front)
    (= (drive-cost home table-front) 8) (= (drive-cost table-front home) 8)
    (= (drive-cost home counter-front) 6) (= (drive-cost counter-front home) 6)
    (= (drive-cost table-front counter-front) 5) (= (drive-cost counter-front table-front) 5)
    (= (drive-cost home home) 0) (= (drive-cost table-front table-front) 0) (= (drive-cost counter-front counter-front) 0)
    (= (arm-cost tucked extended) 3) (= (arm-cost extended tucked) 3)
    (= (arm-cost tucked tucked) 0) (= (arm-cost extended extended) 0)
    (= (grasp-cost t-can) 2) (= (grasp-cost t-cup1) 2) (= (grasp-cost t-cup2) 2)
    (= (grasp-cost t-side1) 2) (= (grasp-cost t-side2) 2) (= (grasp-cost c-spot) 2)
    (= (release-cost t-can) 1) (= (release-cost t-cup1) 1) (= (release-cost t-cup2) 1)
    (= (release-cost t-side1) 1) (= (release-cost t-side2) 1) (= (release-cost c-spot) 1))
  (:goal (item-at can c-spot))
  (:metric minimize (total-cost)))
