"""Optimisation: objective terms, candidate initialisation, the batched solver, selection.

    from interact.optim import optimise
    result = optimise("sitting on the bench", "bench")     # -> Result
    result.save("out/bench")
"""

from interact import lazy_exports
from interact.optim.config import OptimConfig, Stage, Weights

__all__ = ["OptimConfig", "Stage", "Weights", "optimise", "Result"]


__getattr__ = lazy_exports(__name__, {"optimise": "interact.optim.run", "Result": "interact.optim.run"})
