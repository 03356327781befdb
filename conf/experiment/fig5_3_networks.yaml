# @package _global_
# Fig. 5.3, §5.2: the FTDNN against an MLP and a layered recurrent network, ten seeds.
# selfrep compare-lrn-mlp experiment=fig5_3_networks
compare:
  seeds: 10
