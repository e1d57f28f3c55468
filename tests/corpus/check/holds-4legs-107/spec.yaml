# Checker golden corpus (tests/corpus/check/generate.py), candidate 107: 4 legs, adjacency [[0, 1], [1, 2], [2, 3]], order [3, 2, 0, 1], grouped gait.
version: 1
name: "corpus-107"
doc: "Behavior network of the free-gait hexapod (paper, section 3): six contact_leg, free_leg and step_leg behaviors, posture (roll, pitch, clearance), support, and the walking sequence raise_legs -> move_body -> lower_legs, with move_legs recovering the free legs."
robot:
  legs: 4
  adjacency:
    [[0, 1], [1, 2], [2, 3]]
  sets:
    left:
      [0, 1]
    right:
      [2, 3]
  geometry:
    kind: "articulated"
    dof: 18
    body_length: "0.60 m"
    body_width: "0.30 m"
    tread: "0.60 m"
    stride: "0.24 m"
    step_height: "0.18 m"
    mass: "30 kg"
    cog:
      [0.0, 0.0]
    min_margin: "0.025 m"
    leg:
      coxa: "0.06 m"
      femur: "0.22 m"
      tibia: "0.28 m"
messages:
  capacity: 4
  max_delay: 0
  response_bound: 1
behaviors:
  contact_leg:
    per: "leg"
    exhibited_by: "operator"
    params:
      contact_force:
        default: "20 N"
        unit: "N"
        range:
          [1, 200]
        doc: "force that counts as ground contact"
      seek_speed:
        default: "0.05 m/s"
        unit: "m/s"
        range:
          [0.005, 0.5]
  free_leg:
    per: "leg"
    params:
      lift_height:
        default: "0.10 m"
        unit: "m"
        range:
          [0, 0.4]
        doc: "how high the foot is lifted"
      bump_force:
        default: "40 N"
        unit: "N"
        range:
          [5, 500]
        doc: "contact force that counts as a bump"
  step_leg:
    per: "leg"
    params:
      stroke_speed:
        default: "0.05 m/s"
        unit: "m/s"
        range:
          [0, 0.5]
  roll:
    exhibited_by: "operator"
    params:
      desired_roll:
        default: "0 deg"
        unit: "rad"
        range:
          [-0.5, 0.5]
  pitch:
    exhibited_by: "operator"
    params:
      desired_pitch:
        default: "0 deg"
        unit: "rad"
        range:
          [-0.6, 0.6]
  clearance:
    exhibited_by: "operator"
    params:
      desired_clearance:
        default: "0.20 m"
        unit: "m"
        range:
          [0.05, 0.4]
  support:
    exhibited_by: "operator"
  raise_legs:
    exhibited_by: "operator"
    params:
      gait:
        default: "grouped"
        choices:
          ["grouped", "wave", "free"]
  move_body:
    params:
      body_speed:
        default: "0.02 m/s"
        unit: "m/s"
        range:
          [0, 0.3]
  lower_legs: {}
  move_legs:
    params:
      swing_speed:
        default: "0.10 m/s"
        unit: "m/s"
        range:
          [0, 1]
links:
  - from: "free_leg[i]"
    to: "contact_leg[i]"
    kind: "inhibit"
    for: "i in legs"
  - from: "contact_leg[i]"
    to: "free_leg[i]"
    kind: "inhibit"
    for: "i in legs"
  - from: "raise_legs"
    to: "contact_leg[i]"
    kind: "inhibit"
    for: "i in legs"
    when: "selected(i) and not placing"
  - from: "free_leg[i]"
    to: "step_leg[i]"
    kind: "inhibit"
    for: "i in legs"
  - from: "free_leg[i]"
    to: "move_body"
    kind: "inhibit"
    for: "i in legs"
    when: "bump(i)"
  - from: "support"
    to: "free_leg[j]"
    kind: "inhibit"
    for: "i in legs, j in adjacent(i)"
    when: "free(i)"
  - from: "support"
    to: "contact_leg[j]"
    kind: "exhibit"
    for: "i in legs, j in adjacent(i)"
    when: "free(i)"
  - from: "raise_legs"
    to: "free_leg[i]"
    kind: "exhibit"
    for: "i in legs"
    when: "selected(i) and not placing"
  - from: "raise_legs"
    to: "move_body"
    kind: "exhibit"
    when: "moving"
  - from: "raise_legs"
    to: "move_legs"
    kind: "exhibit"
    when: "moving"
  - from: "move_body"
    to: "step_leg[i]"
    kind: "exhibit"
    for: "i in legs"
  - from: "move_body"
    to: "lower_legs"
    kind: "exhibit"
    when: "moved"
  - from: "lower_legs"
    to: "contact_leg[i]"
    kind: "exhibit"
    for: "i in legs"
    when: "lowering(i)"
  - from: "lower_legs"
    to: "raise_legs"
    kind: "exhibit"
gaits:
  wave:
    [[3], [2], [0], [1]]
  grouped:
    [[0, 3], [2], [1]]
invariants:
  - name: "adjacent-never-both-free"
    never: "free(i) and free(j)"
    for: "(i, j) in adjacency"
    doc: "section 3.1, the support rule"
  - name: "free-contact-exclusive"
    never: "active(free_leg[i]) and active(contact_leg[i])"
    for: "i in legs"
    doc: "section 2.2 (Fig. 3), free and contact foot are mutually exclusive"
  - name: "cog-in-support"
    always: "stable"
    doc: "section 3.1, the centre of gravity stays inside the support polygon"
  - name: "no-leg-recovered-twice"
    never: "recovering(i) and recovered_last(i)"
    for: "i in legs"
    doc: "sections 3.2 and 4.1"
