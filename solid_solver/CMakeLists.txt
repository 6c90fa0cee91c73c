# solid_solver: the FE/DE rock participant (paper §4). Issue "Solid solver" builds it.
