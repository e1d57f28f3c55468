behaviors:
  contact_leg: {exhibited_by: operator}
  free_leg:
    params:
      lift_height: {default: 0.1 m, unit: m, range: [0, 0.4]}
  raise_legs: {exhibited_by: operator}
links:
  - {from: "free_leg[i]", to: "contact_leg[i]", kind: inhibit, for: "i in legs"}
  - {from: raise_legs, to: "free_leg[i]", kind: exhibit, for: "i in legs", when: "selected(i)"}
gaits:
  tripod: [[0, 2, 4], [1, 3, 5]]
invariants:
  - {name: adjacent-never-both-free, never: "free(i) and free(j)", for: "(i, j) in adjacency"}
