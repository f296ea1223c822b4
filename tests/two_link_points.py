"""Random parameter points shared by the model tests."""

from __future__ import annotations

import numpy as np


def random_two_link(rng: np.random.Generator, p: int) -> dict[str, np.ndarray]:
    """``p`` random two-link parameter points (stable and unstable, positive and negative k)."""
    return dict(
        l1=rng.uniform(0.5, 2, p),
        l2=rng.uniform(0.5, 2, p),
        c_t=rng.uniform(0.5, 2, p),
        c_n=rng.uniform(0.5, 3, p),
        h1=rng.uniform(-1, 1, p),
        h2=rng.uniform(0.2, 1, p),
        k=rng.uniform(-0.3, 1, p),
        b_x=rng.uniform(0.5, 2, p),
        eps=rng.uniform(0, 1, p),
        omega=rng.uniform(0.1, 10, p),
    )
