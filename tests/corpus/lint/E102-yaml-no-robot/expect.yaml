# YAML-level trap: no-robot
intent: E102
exit: 1
xfail: "a spec without 'robot' still gets the gait checks: E302 'CoG margin -inf m < min_margin 0.000 m' for every gait group, a consequence of the missing robot, not a finding"
diagnostics:
  - {code: E102, line: 1, col: 1}
