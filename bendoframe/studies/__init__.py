"""Studies built from many runs: parameter sweeps, convergence studies and the paper's figures."""
