version: 1
name: mini
robot:
  legs: 6
  adjacency: [[0, 1], [1, 2], [3, 4], [4, 5], [0, 3], [1, 4], [2, 5]]
  geometry:
    body_length: 0.6 m
    tread: 0.6 m
    stride: 0.24 m
    step_height: 0.18 m
    mass: 30 kg
    min_margin: 0.025 m
    leg: {coxa: 0.06 m, femur: 0.22 m, tibia: 0.28 m}
behaviors:
  contact_leg: {exhibited_by: operator}
  free_leg:
    params:
      lift_height: {default: 0.1 m, unit: m, range: [0, 0.4]}
  raise_legs: {exhibited_by: operator}
links:
  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in range(5)"}
  - {from: raise_legs, to: "free_leg[i]", kind: exhibit, for: "i in legs", when: "selected(i)"}
gaits:
  tripod: [[0, 2, 4], [1, 3, 5]]
invariants:
  - {name: adjacent-never-both-free, never: "free(i) and free(j)", for: "(i, j) in adjacency"}
