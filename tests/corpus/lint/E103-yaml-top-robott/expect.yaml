# YAML-level trap: top-robott
intent: E103
exit: 1
xfail: "a spec without 'robot' still gets the gait checks: E302 'CoG margin -inf m < min_margin 0.000 m' for every gait group, a consequence of the missing robot, not a finding"
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E103, line: 3, col: 1}
