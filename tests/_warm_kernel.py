"""A papermill engine that runs many parameter sets of one notebook in one warm kernel.

Starting a kernel and importing numpy, scipy, matplotlib, plotly and quatplan costs 1-2 s, more
than most of the battery's notebook runs themselves (tests/test_notebooks_rerun.py). The
``"warm"`` engine keeps one kernel alive per :class:`WarmKernel` and, before every run, puts it
back into the state of a fresh kernel as far as a notebook can tell:

- the user namespace, the input and output history and the execution counter (``%reset -f``,
  execution count 1);
- the working directory, ``sys.path``, ``sys.argv``;
- numpy's print options, floating-point error handling and global random state, Python's
  ``random`` state;
- matplotlib's rcParams (as after ``%matplotlib inline``) and its open figures;
- plotly's default renderer and template;
- the warning filters, and every module's record of warnings already shown (so that a warning
  is shown again, as it would be in a fresh kernel).

The kernel's client (its channels) is kept from run to run too: starting one waits 0.2 s for the
kernel's IOPub to go quiet, on every run. Imported modules stay imported: that is the point. A
notebook that changes the state of a module in another way would leak into the next run;
``test_warm_kernel_does_not_leak`` compares warm runs with fresh-kernel runs output by output to
catch that.

Usage::

    with WarmKernel(cwd) as warm:
        papermill.execute_notebook(nb, None, parameters=..., engine_name="warm", warm=warm)
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from papermill.clientwrap import PapermillNotebookClient
from papermill.engines import NBClientEngine, papermill_engines
from papermill.utils import merge_kwargs, remove_args

ENGINE = "warm"

# Run once in a new kernel, before any notebook: take the snapshot that every reset restores.
_SNAPSHOT = r"""
%matplotlib inline
def _qp_warm_snapshot():
    import os, random, sys, types, warnings
    import matplotlib, matplotlib.pyplot, numpy, plotly.io
    m = types.ModuleType("_qp_warm")
    m.cwd, m.path, m.argv = os.getcwd(), list(sys.path), list(sys.argv)
    m.print, m.err = numpy.get_printoptions(), numpy.geterr()
    m.np_random, m.random = numpy.random.get_state(), random.getstate()
    m.rc = {k: v for k, v in matplotlib.rcParams.items() if k != "backend"}
    m.plotly = (plotly.io.renderers.default, plotly.io.templates.default)
    m.warnings = list(warnings.filters)

    def restore(cwd):
        import gc
        os.chdir(cwd)
        sys.path[:], sys.argv[:] = m.path, m.argv
        numpy.set_printoptions(**m.print)
        numpy.seterr(**m.err)
        numpy.random.set_state(m.np_random)
        random.setstate(m.random)
        matplotlib.pyplot.close("all")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")     # deprecated rcParams warn when set
            matplotlib.rcParams.update(m.rc)
        plotly.io.renderers.default, plotly.io.templates.default = m.plotly
        warnings.filters[:] = m.warnings
        warnings._filters_mutated()             # forget which warnings were already shown
        for mod in list(sys.modules.values()):
            reg = getattr(mod, "__warningregistry__", None)
            if isinstance(reg, dict):
                reg.clear()
        gc.collect()
        # What survives is the modules' state, not a run's garbage: frozen out of the
        # collector's way, so that the next reset's collections (ours and %reset's) scan only
        # what the next run leaves (0.25 s a run instead of 0.55). It stays alive until the
        # kernel ends, as imported modules do anyway.
        gc.freeze()

    m.restore = restore
    sys.modules["_qp_warm"] = m
_qp_warm_snapshot()
"""

_RESET = r"""
%reset -f
import _qp_warm
_qp_warm.restore({cwd!r})
del _qp_warm
get_ipython().execution_count = 1
"""


class WarmKernel:
    """One kernel for many runs of the ``"warm"`` engine (a context manager).

    Parameters
    ----------
    cwd : str or Path
        The working directory of every run (the notebooks' folder, for their relative paths).
    kernel_name : str
    """

    def __init__(self, cwd, kernel_name: str = "python3"):
        self.cwd = str(Path(cwd).resolve())
        self.kernel_name = kernel_name
        self._sockets = tempfile.TemporaryDirectory(prefix="qp-warm-")
        self.kc = None  # one client for every run: see WarmEngine
        self.ready = False  # a kernel started and its snapshot taken
        self.runs = 0  # notebooks run so far
        self.starts = 0  # kernel starts (1 unless a run killed the kernel)
        self.km = self._manager()

    def _manager(self):
        from jupyter_client.manager import AsyncKernelManager

        # IPC sockets, as the report build uses (no TCP ports, no warning about them); one
        # prefix per manager, since a new one follows a kernel that died
        return AsyncKernelManager(
            kernel_name=self.kernel_name,
            transport="ipc",
            ip=str(Path(self._sockets.name) / f"k{self.starts}"),
        )

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.shutdown()

    def _stop(self) -> None:
        from jupyter_core.utils import run_sync

        if self.kc is not None:
            self.kc.stop_channels()
            self.kc = None
        if self.km.has_kernel:
            run_sync(self.km.shutdown_kernel)(now=True)

    def replace_kernel(self) -> None:
        """After a run that killed the kernel (or failed to take the snapshot): a new manager,
        so that the next run starts a new kernel. The old manager still holds the dead kernel
        and cannot start another."""
        self._stop()
        self.ready = False
        self.km = self._manager()

    def shutdown(self) -> None:
        self._stop()
        self._sockets.cleanup()


class _WarmClient(PapermillNotebookClient):
    """Papermill's client, with the warm kernel's reset before the notebook's first cell."""

    warm: WarmKernel | None = None

    def papermill_execute_cells(self):
        self._run_hidden(_RESET.format(cwd=self.warm.cwd))
        super().papermill_execute_cells()

    def _run_hidden(self, code: str) -> None:
        msg_id = self.kc.execute(code, silent=True, store_history=False)
        reply = self.wait_for_reply(msg_id)
        if reply is None or reply["content"]["status"] != "ok":
            content = {} if reply is None else reply["content"]
            raise RuntimeError(
                f"warm kernel reset failed: {content.get('ename')}: {content.get('evalue')}"
            )


class WarmEngine(NBClientEngine):
    """Papermill engine ``"warm"``: runs the notebook in ``warm`` (a :class:`WarmKernel`)."""

    @classmethod
    def execute_managed_notebook(
        cls,
        nb_man,
        kernel_name,
        log_output=False,
        stdout_file=None,
        stderr_file=None,
        start_timeout=60,
        execution_timeout=None,
        warm=None,
        **kwargs,
    ):
        if warm is None:
            raise ValueError("the warm engine needs warm=WarmKernel(...)")
        kwargs = remove_args(["input_path", "timeout", "startup_timeout"], **kwargs)
        final = merge_kwargs(
            kwargs,
            timeout=execution_timeout,
            startup_timeout=start_timeout,
            kernel_name=kernel_name,
            log_output=log_output,
            stdout_file=stdout_file,
            stderr_file=stderr_file,
        )
        from jupyter_core.utils import run_sync

        started = warm.ready
        client = _WarmClient(nb_man, km=warm.km, **final)
        client.warm = warm
        # The kernel's client is kept from run to run, as JupyterLab keeps one for many
        # executions (replies and outputs are matched to their request by message id): a new
        # client would wait for the kernel and then 0.2 s more for IOPub to go quiet
        # (jupyter_client's wait_for_ready), on every run.
        client.kc = warm.kc if started else None
        ok = False
        try:
            with client.setup_kernel(cleanup_kc=False):
                warm.kc = client.kc
                if not started:
                    warm.starts += 1
                    client._run_hidden(_SNAPSHOT)
                    warm.ready = True
                client.papermill_execute_cells()
                info = client.wait_for_reply(client.kc.kernel_info())
                nb_man.nb.metadata["language_info"] = info["content"]["language_info"]
            ok = True
        finally:
            warm.runs += 1
            if not ok and not (warm.ready and run_sync(warm.km.is_alive)()):
                warm.kc = client.kc
                warm.replace_kernel()  # the next run starts a new kernel
        return nb_man.nb


papermill_engines.register(ENGINE, WarmEngine)
