# Focused time-delay network: current angle + `delays` past ones per servo, tanh hidden layer.
kind: ftdnn
delays: 2
hidden: 5
