"""One BLAS thread for the course's numerics (imported by the numerical modules, not by the grader).

The course's matrices have a handful of rows. For them a second BLAS thread is pure overhead, and on a
busy machine (two cores shared with a browser, or with a second kernel) it makes a 4 x 4 matrix
exponential cost 16 ms instead of 0.1 ms: every explorer frame would pay that. The limit is applied
once, to numpy's and scipy's BLAS, when the first numerical module is imported.
"""

import numpy  # noqa: F401  (loads numpy's BLAS, so that the limit reaches it)
import scipy.linalg  # noqa: F401  (and scipy's)
from threadpoolctl import threadpool_limits

threadpool_limits(limits=1, user_api="blas")
