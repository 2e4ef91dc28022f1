"""nbval: start a notebook's kernel again if the first start gets no answer.

With the suite on several processes (``make test`` uses pytest-xdist), kernels, Dask clusters
and forked sweep workers start side by side; now and then a kernel's start gets no answer (a
port taken between jupyter_client choosing it and the kernel binding it, or a machine loaded
with other jobs), and nbval then errors every cell of that notebook.  A second start with fresh
ports is what a person would do; a kernel that fails twice is still an error.
"""
import logging

import nbval.kernel

_start_new_kernel = nbval.kernel.start_new_kernel


def _start_with_one_retry(*args, **kwargs):
    try:
        return _start_new_kernel(*args, **kwargs)
    except RuntimeError as err:
        logging.getLogger("nbval").warning("kernel start failed (%s); starting it again", err)
        return _start_new_kernel(*args, **kwargs)


nbval.kernel.start_new_kernel = _start_with_one_retry
