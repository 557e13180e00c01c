# Cython declarations of ge/fitnesses/runner.py: the compiled types it joins.

from bt.flat cimport FlatTree
from recon_env.world cimport Blue, World
