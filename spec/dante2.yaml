# yaml-language-server: $schema=../src/hexnet/spec/schema.json
#
# Dante II, the frame-walking robot that descended into Mount Spurr (Wettergreen & Thorpe,
# sections 2.2 and 2.3; its behavior network is the one Figure 5 generalises).
# Two frames of four vertically actuated legs translate relative to each other:
# legs 0,1,2,3 form one frame and 4,5,6,7 the other. Front legs are 0,2,4,6; rear 1,3,5,7
# (section 2.3). 10 DOF: 8 vertical leg actuators and the frames' translation and turn.
version: 1
name: dante2
doc: >-
  Dante II's behavior-based gait controller (section 2.2): eight contact foot behaviors to
  stand, roll, pitch and clearance to posture, eight free foot behaviors to step, and one
  each of raise legs, move body and lower legs to walk.

robot:
  legs: 8
  # Each leg of one frame stands beside the leg of the other frame at the same corner: a
  # frame may lift only while the other frame's corner legs support.
  adjacency: [[0, 4], [1, 5], [2, 6], [3, 7]]
  sets:
    inner: [0, 1, 2, 3]
    outer: [4, 5, 6, 7]
    front: [0, 2, 4, 6]
    rear: [1, 3, 5, 7]
  geometry:
    kind: frame_walker
    dof: 10
    body_length: 3.0 m
    body_width: 2.0 m
    tread: 2.4 m
    stride: 1.0 m            # frame-to-frame translation per step
    step_height: 0.5 m
    leg_stroke: 1.0 m        # vertical travel of each leg
    mass: 770 kg
    cog: [0.0, 0.0]
    min_margin: 0.20 m
    # Feet stand under their hips (vertical legs): inner frame at the corners of a
    # 1.8 m x 2.0 m rectangle, outer frame at 2.6 m x 2.4 m.
    hips:
      - [0.9, 1.0]    # 0 inner front left
      - [-0.9, 1.0]   # 1 inner rear left
      - [0.9, -1.0]   # 2 inner front right
      - [-0.9, -1.0]  # 3 inner rear right
      - [1.3, 1.2]    # 4 outer front left
      - [-1.3, 1.2]   # 5 outer rear left
      - [1.3, -1.2]   # 6 outer front right
      - [-1.3, -1.2]  # 7 outer rear right

messages: {capacity: 4, max_delay: 0, response_bound: 1}  # see spec/hexapod.yaml


behaviors:
  # Section 2.1: contact foot moves a supporting foot down until contact is restored.
  contact_leg:
    per: leg
    exhibited_by: operator
    params:
      contact_force: {default: 2000 N, unit: N, range: [100, 20000]}
      seek_speed: {default: 0.05 m/s, unit: m/s, range: [0.005, 0.5]}
  # Section 2.2: free foot keeps a foot clear and raises it on a bump.
  free_leg:
    per: leg
    params:
      lift_height: {default: 0.30 m, unit: m, range: [0, 1.0]}
      bump_force: {default: 1500 N, unit: N, range: [100, 20000]}
  # Section 2.3 (Fig. 4): pitch moves front legs down and rear legs up; clearance raises
  # or lowers the whole mechanism.
  roll:
    exhibited_by: operator
    params:
      desired_roll: {default: 0 deg, unit: rad, range: [-0.4, 0.4]}
  pitch:
    exhibited_by: operator
    params:
      desired_pitch: {default: 0 deg, unit: rad, range: [-0.6, 0.6]}
  clearance:
    exhibited_by: operator
    params:
      desired_clearance: {default: 0.6 m, unit: m, range: [0.3, 0.9]}
  # Section 2.2: raise legs coordinates the lift of a group of legs.
  raise_legs:
    exhibited_by: operator
    params:
      gait: {default: frame, choices: [frame], doc: Dante II walks by frames only}
  # Section 2.2: move body controls the body (here: frame) position servo reference.
  move_body:
    params:
      body_speed: {default: 0.011 m/s, unit: m/s, range: [0, 0.05], doc: "0.67 m/min sprint (section 5)"}
  # Section 2.2: lower legs places the raised frame back on the ground.
  lower_legs: {}

links:
  # Section 2.2: free foot inhibits the contact foot of the same foot ...
  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}
  # Arbitration both ways (section 2.2: "when one is exhibited it directly inhibits those with
  # which it competes"): contact_leg holds its own free_leg inhibited, and raise_legs inhibits
  # the contact_leg of each leg it raises. So free_leg can only become active after its
  # contact_leg has let go: under asynchronous delivery the two are never active together
  # (with free_leg's inhibit alone, both are active until that inhibit arrives).
  - {from: "contact_leg[i]", to: "free_leg[i]", kind: inhibit, for: "i in legs"}
  - {from: raise_legs, to: "contact_leg[i]", kind: inhibit, for: "i in legs", when: "selected(i) and not placing"}
  # ... and, on a vertical or horizontal bump, inhibits move body and raises the leg.
  - {from: "free_leg[i]", to: move_body, kind: inhibit, for: "i in legs", when: "bump(i)"}
  # Section 2.2: raise legs exhibits a set of free foot processes, then (once free) move body.
  - {from: raise_legs, to: "free_leg[i]", kind: exhibit, for: "i in legs", when: "selected(i) and not placing"}
  - {from: raise_legs, to: move_body, kind: exhibit, when: moving}
  # Section 2.2: move body, in turn, signals lower legs, completing the step cycle.
  - {from: move_body, to: lower_legs, kind: exhibit, when: moved}
  - {from: lower_legs, to: "contact_leg[i]", kind: exhibit, for: "i in legs", when: "lowering(i)"}
  - {from: lower_legs, to: raise_legs, kind: exhibit}

# Section 2.3: "In groups of four (legs 0,1,2,3 and 4,5,6,7), legs raise up, hold in the air
# during body motion, and then lower down to support."
gaits:
  frame:
    groups: [[0, 1, 2, 3], [4, 5, 6, 7]]
    doc: frame walking, one frame of four legs at a time

invariants:
  - name: adjacent-never-both-free
    never: "free(i) and free(j)"
    for: "(i, j) in adjacency"
  - name: free-contact-exclusive
    never: "active(free_leg[i]) and active(contact_leg[i])"
    for: "i in legs"
  - name: cog-in-support
    always: stable
  - name: no-leg-recovered-twice
    never: "recovering(i) and recovered_last(i)"
    for: "i in legs"
