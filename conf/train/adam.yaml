method: adam
epochs: 2000
lr: 0.01
