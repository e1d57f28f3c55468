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
  adjacency: [[0, 