# @package _global_
# selfrep evolve --library experiment=library_spin: the library shipped before the per-body
# recipe (docs/experiments.md, "A period per body"): every turn scored θ / (1 + 20·travel)
# in both phases on the 24-tick training wave, dispatched in forward's order.
turn_order: forward
body_turns: []
