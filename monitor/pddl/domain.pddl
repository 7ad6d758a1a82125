; vigil domain for the paper's robot language L.
; Relations of L are binary predicates over the robot, the person and the objects of L.
; Ecological actions change only the robot's state (where it is, what it sees, its arm and
; hand); transformation actions change the world and are durable: each is split into a
; -start and an -end action, and a plan holds at most one transformation (start + end).
(define (domain vigil)
  (:requirements :strips :typing :negative-preconditions :conditional-effects)
  (:types
    entity - object
    agent thing support - entity
    robot person - agent
    item - thing
    surface container - support
    furniture - surface
    table shelf chair - furniture
    floor - surface
    toolbox - container
    door tv_monitor - entity
    brush cup hammer spray_bottle screwdriver spanner - item)

  (:predicates
    ; relations of L (binary)
    (found ?a - agent ?e - entity)          ; Found: the agent has localised the entity
    (close_to ?a - agent ?e - entity)       ; CloseTo
    (holding ?a - agent ?t - thing)         ; Holding
    (on ?t - thing ?s - support)            ; On
    (inside ?t - thing ?c - container)      ; Inside
    (free ?a - agent ?t - thing)            ; Free: nothing rests on or blocks the thing
    (in_front ?e - entity ?f - entity)      ; InFront, from the robot's point of view
    (left_of ?e - entity ?f - entity)       ; Left
    (right_of ?e - entity ?f - entity)      ; Right
    (under ?e - entity ?f - entity)         ; Under
    (behind ?e - entity ?f - entity)        ; Behind
    (clear ?a - agent ?s - support)         ; Clear: room on the support to place a thing
    (empty ?a - agent ?c - container)       ; Empty
    ; robot state
    (away ?r - robot)                       ; close to nothing: exactly one of away / close_to
    (hand_free ?r - robot)
    (hand_open ?r - robot)
    (arm_raised ?r - robot)
    (lid_open ?c - container)
    (gaze_moved ?r - robot)                 ; bookkeeping: the visual search drives look/move
    (base_moved ?r - robot)
    ; durable transformations in progress
    (grasping ?r - robot ?t - thing)
    (placing ?r - robot ?t - thing ?s - support)
    (inserting ?r - robot ?t - thing ?c - container)
    (handing_over ?r - robot ?t - thing ?p - person)
    (opening ?r - robot ?c - container)
    (closing ?r - robot ?c - container)
    (lifting ?r - robot ?t - thing)
    (pushing ?r - robot ?e - entity)
    (spinning ?r - robot ?t - thing)
    (disposing ?r - robot ?t - thing ?c - container)
    (lifted ?t - thing)
    (pushed ?e - entity)
    (spun ?t - thing))

  ; ---------------------------------------------------------------- ecological actions
  (:action localize
    :parameters (?r - robot ?e - entity)
    :precondition (not (found ?r ?e))
    :effect (found ?r ?e))
  (:action approach
    :parameters (?r - robot ?e - entity)
    :precondition (and (found ?r ?e) (away ?r))
    :effect (and (close_to ?r ?e) (not (away ?r))))
  (:action leave  ; close to nothing after: near an item on the floor, the robot is near both
    :parameters (?r - robot ?e - entity)
    :precondition (close_to ?r ?e)
    :effect (and (not (close_to ?r ?e)) (forall (?x - entity) (not (close_to ?r ?x))) (away ?r)))
  (:action look_up :parameters (?r - robot) :effect (gaze_moved ?r))
  (:action look_down :parameters (?r - robot) :effect (gaze_moved ?r))
  (:action look_left :parameters (?r - robot) :effect (gaze_moved ?r))
  (:action look_right :parameters (?r - robot) :effect (gaze_moved ?r))
  (:action move_forward :parameters (?r - robot) :effect (base_moved ?r))
  (:action move_backward :parameters (?r - robot) :effect (base_moved ?r))
  (:action turn_left :parameters (?r - robot) :effect (base_moved ?r))
  (:action turn_right :parameters (?r - robot) :effect (base_moved ?r))
  (:action rise_arm
    :parameters (?r - robot)
    :precondition (not (arm_raised ?r))
    :effect (arm_raised ?r))
  (:action lower_arm
    :parameters (?r - robot)
    :precondition (arm_raised ?r)
    :effect (not (arm_raised ?r)))
  (:action open_hand
    :parameters (?r - robot)
    :precondition (and (hand_free ?r) (not (hand_open ?r)))
    :effect (hand_open ?r))
  (:action close_hand
    :parameters (?r - robot)
    :precondition (hand_open ?r)
    :effect (not (hand_open ?r)))

  ; ------------------------------------------------------- transformation actions (durable)
  ; a grasp reaches down to the object (the arm is no longer raised) and ends carrying it
  (:action grasp_start
    :parameters (?r - robot ?t - thing ?s - support)
    :precondition (and (found ?r ?t) (close_to ?r ?s) (on ?t ?s) (hand_free ?r) (hand_open ?r)
                       (free ?r ?t))
    :effect (and (grasping ?r ?t) (not (arm_raised ?r))))
  (:action grasp_end
    :parameters (?r - robot ?t - thing ?s - support)
    :precondition (and (grasping ?r ?t) (on ?t ?s) (close_to ?r ?s))
    :effect (and (holding ?r ?t) (not (grasping ?r ?t)) (not (on ?t ?s)) (not (hand_free ?r))
                 (not (hand_open ?r)) (arm_raised ?r)))
  (:action grasp_from_inside_start
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (found ?r ?t) (close_to ?r ?c) (inside ?t ?c) (lid_open ?c) (hand_free ?r)
                       (hand_open ?r))
    :effect (and (grasping ?r ?t) (not (arm_raised ?r))))
  (:action grasp_from_inside_end
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (grasping ?r ?t) (inside ?t ?c) (close_to ?r ?c))
    :effect (and (holding ?r ?t) (not (grasping ?r ?t)) (not (inside ?t ?c)) (not (hand_free ?r))
                 (not (hand_open ?r)) (arm_raised ?r)))
  (:action place_start
    :parameters (?r - robot ?t - thing ?s - support)
    :precondition (and (holding ?r ?t) (found ?r ?s) (close_to ?r ?s) (clear ?r ?s))
    :effect (placing ?r ?t ?s))
  (:action place_end
    :parameters (?r - robot ?t - thing ?s - support)
    :precondition (and (placing ?r ?t ?s) (close_to ?r ?s))
    :effect (and (on ?t ?s) (not (placing ?r ?t ?s)) (not (holding ?r ?t)) (hand_free ?r)
                 (hand_open ?r)))
  (:action put_inside_start
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (holding ?r ?t) (found ?r ?c) (close_to ?r ?c) (lid_open ?c))
    :effect (inserting ?r ?t ?c))
  (:action put_inside_end
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (inserting ?r ?t ?c) (close_to ?r ?c))
    :effect (and (inside ?t ?c) (not (inserting ?r ?t ?c)) (not (holding ?r ?t)) (hand_free ?r)
                 (hand_open ?r) (not (empty ?r ?c))))
  (:action hand_over_start
    :parameters (?r - robot ?t - thing ?p - person)
    :precondition (and (holding ?r ?t) (found ?r ?p) (close_to ?r ?p) (arm_raised ?r))
    :effect (handing_over ?r ?t ?p))
  (:action hand_over_end
    :parameters (?r - robot ?t - thing ?p - person)
    :precondition (and (handing_over ?r ?t ?p) (close_to ?r ?p))
    :effect (and (holding ?p ?t) (not (handing_over ?r ?t ?p)) (not (holding ?r ?t)) (hand_free ?r)
                 (hand_open ?r)))
  (:action open_start
    :parameters (?r - robot ?c - container)
    :precondition (and (found ?r ?c) (close_to ?r ?c) (hand_free ?r) (not (lid_open ?c)))
    :effect (opening ?r ?c))
  (:action open_end
    :parameters (?r - robot ?c - container)
    :precondition (and (opening ?r ?c) (close_to ?r ?c))
    :effect (and (lid_open ?c) (not (opening ?r ?c))))
  (:action close_start
    :parameters (?r - robot ?c - container)
    :precondition (and (found ?r ?c) (close_to ?r ?c) (hand_free ?r) (lid_open ?c))
    :effect (closing ?r ?c))
  (:action close_end
    :parameters (?r - robot ?c - container)
    :precondition (and (closing ?r ?c) (close_to ?r ?c))
    :effect (and (not (lid_open ?c)) (not (closing ?r ?c))))
  (:action lift_start
    :parameters (?r - robot ?t - thing)
    :precondition (holding ?r ?t)
    :effect (lifting ?r ?t))
  (:action lift_end
    :parameters (?r - robot ?t - thing)
    :precondition (lifting ?r ?t)
    :effect (and (lifted ?t) (not (lifting ?r ?t))))
  (:action push_start
    :parameters (?r - robot ?e - entity)
    :precondition (and (close_to ?r ?e) (hand_free ?r))
    :effect (pushing ?r ?e))
  (:action push_end
    :parameters (?r - robot ?e - entity)
    :precondition (pushing ?r ?e)
    :effect (and (pushed ?e) (not (pushing ?r ?e))))
  (:action spin_start
    :parameters (?r - robot ?t - thing)
    :precondition (holding ?r ?t)
    :effect (spinning ?r ?t))
  (:action spin_end
    :parameters (?r - robot ?t - thing)
    :precondition (spinning ?r ?t)
    :effect (and (spun ?t) (not (spinning ?r ?t))))
  (:action dispose_start
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (holding ?r ?t) (close_to ?r ?c) (lid_open ?c))
    :effect (disposing ?r ?t ?c))
  (:action dispose_end
    :parameters (?r - robot ?t - thing ?c - container)
    :precondition (and (disposing ?r ?t ?c) (close_to ?r ?c))
    :effect (and (inside ?t ?c) (not (disposing ?r ?t ?c)) (not (holding ?r ?t)) (hand_free ?r)
                 (hand_open ?r))))
