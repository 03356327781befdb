# The hand-placed layout of the thesis's two-generation figure (fig. 4.8–4.14).
# Generation 1: stage 1's module dead ahead; each later one about 35° to the left of where
# the last dock leaves the body, outside the camera's ±30° view, so stages 2 and 3 must
# scan (thesis §4.2), and far enough for the wide arcs in which our chains turn.
# Generation 2 (--generations 2): the same pattern again from where each copy stood after
# fission at seed 0 (the second dispenser presents a second module once the first organism
# has left it). Every dispenser holds two and presents the second once the first has been
# taken and its spot is clear (docs/physics.md, "Where the modules are").
dispensers:
  - {x: 0.45, y: 0.0, yaw: 1.5708, stock: 2}
  - {x: 1.5, y: 0.75, yaw: 0.3, stock: 2}
  - {x: 1.9, y: 2.0, yaw: 1.0, stock: 2}
  - {x: 2.02, y: 2.52, yaw: 2.95, stock: 2}
  - {x: 1.48, y: 3.69, yaw: 1.68, stock: 2}
  - {x: 0.33, y: 4.32, yaw: 2.38, stock: 2}
  - {x: 1.4, y: -0.9, yaw: 0.0, stock: 2}
  - {x: 2.09, y: -2.0, yaw: 0.5, stock: 2}
# A dispenser presents its next module once no organism is this close to its spot (m).
clearance: 0.3
# Docking: the head's front half this close to a presented module (m).
touch_tolerance: 0.005
