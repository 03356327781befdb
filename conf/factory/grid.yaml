# Dispensers placed by rule (selfrep_cli/world/layouts.py): grid, from the seed and the
# generations asked, with stock for the whole colony and the arena growing with it.
dispensers: []
rule:
  kind: grid
clearance: 0.3
touch_tolerance: 0.005
