# yaml-language-server: $schema=../src/hexnet/spec/schema.json
#
# The free-gait hexapod of Wettergreen & Thorpe, "Developing planning and reactive
# control for a hexapod robot" (section numbers below refer to that paper).
# Legs 0,1,2 are on the left, front to back; legs 3,4,5 on the right (DESIGN section 2).
version: 1
name: hexapod
doc: >-
  Behavior network of the free-gait hexapod (paper, section 3): six contact_leg,
  free_leg and step_leg behaviors, posture (roll, pitch, clearance), support, and
  the walking sequence raise_legs -> move_body -> lower_legs, with move_legs
  recovering the free legs.

robot:
  legs: 6
  # Section 3.1: "keeping the adjacent neighbors of each free leg on the ground".
  adjacency: [[0, 1], [1, 2], [3, 4], [4, 5], [0, 3], [1, 4], [2, 5]]
  sets:
    left: [0, 1, 2]
    right: [3, 4, 5]
  # Figure 5: 18 degrees of freedom; stride, tread, step height and body length "of equal scale".
  geometry:
    kind: articulated
    dof: 18
    body_length: 0.60 m
    body_width: 0.30 m
    tread: 0.60 m           # foot-to-foot width
    stride: 0.24 m          # at most about half the body length (0.30 m leaves no margin)
    step_height: 0.18 m
    mass: 30 kg
    cog: [0.0, 0.0]
    min_margin: 0.025 m     # least CoG distance inside the support polygon
    leg: {coxa: 0.06 m, femur: 0.22 m, tibia: 0.28 m}

messages: {capacity: 4, max_delay: 0, response_bound: 1}
# FIFO bound per link; no foot moves while a message is in flight (README, Verification).

behaviors:
  # Section 2.1 (Fig. 2): contact foot moves a supporting foot down until contact is
  # restored; standing is the default, so the operator exhibits every contact_leg.
  contact_leg:
    per: leg
    exhibited_by: operator
    params:
      contact_force: {default: 20 N, unit: N, range: [1, 200], doc: force that counts as ground contact}
      seek_speed: {default: 0.05 m/s, unit: m/s, range: [0.005, 0.5]}
  # Section 2.2 and 5: free foot keeps the foot clear, raises it on a bump; parameterised by
  # how much to lift the leg and what force constitutes a bumping contact.
  free_leg:
    per: leg
    params:
      lift_height: {default: 0.10 m, unit: m, range: [0, 0.4], doc: how high the foot is lifted}
      bump_force: {default: 40 N, unit: N, range: [5, 500], doc: contact force that counts as a bump}
  # Section 3.1: "six step leg behaviors to stroke legs individually".
  step_leg:
    per: leg
    params:
      stroke_speed: {default: 0.05 m/s, unit: m/s, range: [0, 0.5]}
  # Section 2.2 (Fig. 3): posture behaviors adjust every leg, supporting or not.
  roll:
    exhibited_by: operator
    params:
      desired_roll: {default: 0 deg, unit: rad, range: [-0.5, 0.5]}
  pitch:
    exhibited_by: operator
    params:
      desired_pitch: {default: 0 deg, unit: rad, range: [-0.6, 0.6]}
  clearance:
    exhibited_by: operator
    params:
      desired_clearance: {default: 0.20 m, unit: m, range: [0.05, 0.40]}
  # Section 3.1: "If a leg is free, the support behavior inhibits free foot and exhibits
  # contact foot for its adjacent neighbors."
  support:
    exhibited_by: operator
  # Sections 2.2 and 3.1: raise legs lifts a group (gait pattern or free gait) and stores
  # which pattern it applies and the last legs moved.
  raise_legs:
    exhibited_by: operator
    params:
      gait: {default: wave, choices: [wave, tetrapod, tripod, free], doc: gait pattern (section 5)}
  # Section 2.2: move body controls the body position servo reference.
  move_body:
    params:
      body_speed: {default: 0.02 m/s, unit: m/s, range: [0, 0.3]}
  # Section 2.2: lower legs places the free legs back on the ground.
  lower_legs: {}
  # Section 4.1: move legs recovers the free legs; "never the same leg twice in a row" is
  # kept in raise_legs' memory of the last legs moved (DESIGN section 3 allows the merge).
  move_legs:
    params:
      swing_speed: {default: 0.10 m/s, unit: m/s, range: [0, 1]}

# Inside { } flow mappings YAML reads '[' as the start of a list, so indexed
# references are quoted: "free_leg[i]".
links:
  # Section 2.2: free foot inhibits the contact foot of the same foot.
  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in range(5)"}
  # Arbitration both ways (section 2.2: "when one is exhibited it directly inhibits those with
  # which it competes"): contact_leg holds its own free_leg inhibited, and raise_legs inhibits
  # the contact_leg of each leg it raises. So free_leg can only become active after its
  # contact_leg has let go: under asynchronous delivery the two are never active together
  # (with free_leg's inhibit alone, both are active until that inhibit arrives).
  - {from: "contact_leg[i]", to: "free_leg[i]", kind: inhibit, for: "i in legs"}
  - {from: raise_legs, to: "contact_leg[i]", kind: inhibit, for: "i in legs", when: "selected(i) and not placing"}
  # A free leg does not stroke (section 3.1).
  - {from: "free_leg[i]", to: "step_leg[i]", kind: inhibit, for: "i in legs"}
  # Section 2.2: on a vertical or horizontal bump, free foot inhibits move body (the reflex).
  - {from: "free_leg[i]", to: move_body, kind: inhibit, for: "i in legs", when: "bump(i)"}
  # Section 3.1: support keeps the adjacent neighbours of each free leg on the ground.
  - {from: support, to: "free_leg[j]", kind: inhibit, for: "i in legs, j in adjacent(i)", when: "free(i)"}
  - {from: support, to: "contact_leg[j]", kind: exhibit, for: "i in legs, j in adjacent(i)", when: "free(i)"}
  # Section 2.2: raise legs exhibits a set of free foot processes, and releases them once
  # lower legs signals (raise_legs is their only exhibitor, so the release cannot race a
  # stale message on another link) ...
  - {from: raise_legs, to: "free_leg[i]", kind: exhibit, for: "i in legs", when: "selected(i) and not placing"}
  # ... and, once the legs are free, exhibits move body (and move legs, section 4.1).
  - {from: raise_legs, to: move_body, kind: exhibit, when: moving}
  - {from: raise_legs, to: move_legs, kind: exhibit, when: moving}
  # Section 3.1: step leg strokes each supporting leg while the body moves.
  - {from: move_body, to: "step_leg[i]", kind: exhibit, for: "i in legs"}
  # Section 2.2: move body, in turn, signals lower legs.
  - {from: move_body, to: lower_legs, kind: exhibit, when: moved}
  # Lower legs exhibits the contact legs of the legs it lowers and signals raise legs, which
  # places them and, once they support, lifts the next set: the step cycle closes.
  - {from: lower_legs, to: "contact_leg[i]", kind: exhibit, for: "i in legs", when: "lowering(i)"}
  - {from: lower_legs, to: raise_legs, kind: exhibit}

# Section 3.1 and Fig. 6. Wave (crawl): one leg at a time, back to front on each side.
gaits:
  wave:
    groups: [[2], [1], [0], [5], [4], [3]]
    doc: crawling wave gait, five legs support
  tetrapod:
    groups: [[0, 4], [1, 5], [2, 3]]
    doc: legs 0&4, 1&5 and 2&3 step together while four legs support
  tripod:
    groups: [[0, 2, 4], [1, 3, 5]]
    doc: alternating tripods

invariants:
  - name: adjacent-never-both-free
    never: "free(i) and free(j)"
    for: "(i, j) in adjacency"
    doc: section 3.1, the support rule
  - name: free-contact-exclusive
    never: "active(free_leg[i]) and active(contact_leg[i])"
    for: "i in legs"
    doc: section 2.2 (Fig. 3), free and contact foot are mutually exclusive
  - name: cog-in-support
    always: stable
    doc: section 3.1, the centre of gravity stays inside the support polygon
  - name: no-leg-recovered-twice
    never: "recovering(i) and recovered_last(i)"
    for: "i in legs"
    doc: sections 3.2 and 4.1
