"""Fitness plugins shipped with ge: ``recon`` (behaviour-tree rollouts on Recon-v0 and its team
env), ``santafe`` (the artificial ant) and ``gym`` (trees on any Gymnasium env). ge's core never
imports this package: it finds the plugins through the ``ge.fitness`` entry points
(:mod:`ge.plugins`)."""
