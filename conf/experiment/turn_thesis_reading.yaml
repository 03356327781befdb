# @package _global_
# §5.3 read as written: "the first sensory motor feed should be a constant pulse, followed
# by the two out of phase CPG signals for the next two neuron pairs", "dispensed first
# through second then through first followed by the third". The pulse on servo 1 (thesis
# numbering, the tail end), the network trained on out-of-phase waves (a quarter period, 6
# ticks, as the thesis's own travelling wave), dispatched 2 → 1 → 3 a tick apart (the robot
# server's 0.1 s latency: 1/24 of the wave's period). Ours (fig5_4_manoeuvres): the pulse
# on the head joint, trained in phase, the dispatch lag 1/N of a period.
# selfrep manoeuvre -m experiment=turn_thesis_reading
behaviour: anticlockwise
pulse_servo: 1
trained_lag: 6
controller:
  lag_periods: 0.041666667
camera_rate_hz: 0
hydra:
  sweeper:
    params:
      seed: 0,1,2
