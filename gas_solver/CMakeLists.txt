# gas_solver: the detonation-gas participant (paper §3). Issue "Gas solver" builds it.
