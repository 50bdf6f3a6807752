"""One BLAS thread for the many small dense problems of an optimization.

A design evaluates thousands of small eigen-decompositions and products (tens to a few hundred
states). OpenBLAS's threads cost more than they gain at that size: on the 2-core machine of the
book's measurements an MFDRF design of the 10^4-DOF platform (chapter 6, a 92-state modal
plant) took 8.1 s with one thread and 24.7 s with two, the time going to ``scipy.linalg.eig``
and complex products. One thread also makes the optimum independent of the machine's thread
count (with two, the optimizer's end point moves by about 1e-7 relative). ``threadpoolctl`` is
the library that sets a BLAS's thread count at run time (the environment variables act only
before the BLAS is loaded); the limit is lifted when the call returns.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TypeVar

from threadpoolctl import threadpool_limits

__all__ = ["one_blas_thread"]

F = TypeVar("F", bound=Callable)


def one_blas_thread(func: F) -> F:
    """Run ``func`` with the BLAS libraries limited to one thread (restored afterwards).

    Examples
    --------
    >>> from threadpoolctl import threadpool_info
    >>> @one_blas_thread
    ... def threads():
    ...     return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}
    >>> threads() <= {1}
    True
    """

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with threadpool_limits(limits=1, user_api="blas"):
            return func(*args, **kwargs)

    return wrapper
