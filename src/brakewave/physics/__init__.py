"""Pure force laws, numba-compatible: couplings, brakes, resistance and the train's equations
of motion. They are stateless and know nothing of files, solvers or plots."""
