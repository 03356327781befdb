# The official Hydra Ray launcher (hydra/launcher=ray, make setup-ray) on a cluster that is
# already running: RAY_ADDRESS names it (`ray start --head` prints it), or a local one is
# found. The plugin asks for an object store of its own size, which a running cluster
# refuses; null leaves it to the cluster.
defaults:
  - ray

ray:
  init:
    address: ${oc.env:RAY_ADDRESS,auto}
    object_store_memory: null
