"""The one place that sets how the physics is compiled (numba).

`cache=True` keeps the machine code on disk, so only the first run after an install or an edit pays the
compile. numba checks a cached function only against its own source file, not against the functions it calls
from other files, so an edit to, say, `robot/linalg.py` would leave a stale `closed_loop` kernel in use. The cache
therefore lives in a directory named after a hash of every compiled module's source: any edit starts a fresh one.

`error_model="numpy"` lets a division by zero give inf/NaN (which the monitors catch and report as a non-finite
state) instead of raising, and removes a branch from every division in the hot loop. `fastmath={"contract"}`
allows fused multiply-adds (one rounding instead of two; about 10% faster) and nothing else: no reassociation, and
NaN and inf keep their meaning, which the divergence monitors rely on.

Inlining, as measured (benchmarks/simulate.py): every array that crosses a call between compiled functions costs
atomic reference-count operations, which were a third of the kernel's time. So the functions that take arrays and
run at every RK4 stage (rigid-body terms, control law, torque command, coupled solve, n×n linear algebra) use
`compiled_inline` and become one function with the stage; one run went from 0.035 s to 0.030 s. The scalar helpers
(motor equations, dot and cross products) take no arrays and stay plain `compiled`: the compiler inlines them for
free. The cable kinematics stays a separate function: Python calls it too (the start-pose check, the tests), and
inlining it would compile it twice, 1.4 s more of one-time compile.

The same cost applies to a tuple of arrays (every field is counted) and to each read of an array field of a
tuple: the closed loop reads the ~70 arrays of its inputs and buffers as locals once per run and evaluates
the RK4 stages in a loop of its own, with no call per stage or per step (CPU per ICaSbot run 0.074 s -> 0.040 s
with n DOF x m cables). Un-inlining the stage helpers instead made it slower (0.066 s).

The large inlined helpers appear once in the stage: the rigid-body terms of the controller's model and of
the plant come from one copy of their code in a loop over the two bodies, where a second copy had made the stage's
machine code larger (ICaSbot run 0.0284 s -> 0.0249 s, measured back to back).
A view is an array too: the stage's X and Ẋ live in arrays of their own rather than as slices of one state
vector, and the finiteness check is inlined (ICaSbot run CPU 0.0238 s -> 0.0206 s, planar point 0.021 s ->
0.017 s). Under perf, before this, numba's NRT_incref/NRT_decref took about a third of the kernel's time (half for
the 8-cable robot). What was left came from the inlined helpers themselves: each array argument of an inlined call
is an assignment numba counts, some 70 atomic operations per stage of the 8-cable robot, still a third of its
compiled time. The kernel now runs on unowned views of its arrays (unowned.py), which numba does not count
(CPU per run, benchmarks/kernel.py back to back, the same fingerprints: ICaSbot 20.0 -> 16.4 ms, 8-cable 33.8 ->
24.5 ms, planar point 13.7 -> 6.7 ms), at some cost to the first compile (README, Kernel speed). Its
fixed-size buffers are arrays on its own stack (unowned.stack_empty): no allocation, and LLVM keeps what it can
of them in registers (CPU per run, best of two back to back: ICaSbot 16.0 -> 14.7 ms, 8-cable 24.4 -> 20.8 ms,
planar point 6.6 -> 5.5 ms). A product that went through one of them to a sum may then fuse with it into one
multiply-add, which `contract` allows: the ICaSbot's numbers changed in their last bits (with contraction off,
the kernels before and after agree bit for bit).

What inlining costs at the first compile: numba inlines a function by deep-copying its IR, block by block
with the whole scope each time, and then re-analyses the caller, so a large inlined callee costs far more than
compiling it on its own. Code the kernel never runs at a robot size, or runs with its sizes unknown anyway, is
therefore a call instead: the m = n branch of the quadratic distribution and the closed-form distribution (the
8-cable kernel's first compile 34 s -> 22 s, its quadratic run unchanged, a closed-form run ~7% slower), and the
condition monitor branches on the kernel's own argument (the distribution workspace or None), which numba prunes,
so that only the branch of the robot's size compiles (the ICaSbot kernel 7.9 s -> 6.6 s). numba prunes such a
branch only where the argument is None, so the m = n branches test an argument of their own that is None for
m > n (`_integrate_one`: an m > n kernel had inlined and lowered the m = n torque command and monitor too; the
planar point's kernel 26.0 s -> 18.3 s, the 8-cable one 23.8 s -> 16.0 s on a slow day of this host). And the
kernel is the only compiled entry point: the batch loops over its elements in Python, as a compiled loop calling
the kernel would link, re-optimise and re-emit all of the kernel's code a second time (1–3 s at the first run).
For the same reason the tension distribution's later stages, which run only when a bound is active, are a call
by address (robot/distribution/later_stages.py): linked in, their code was three quarters of an m > n kernel's
module, re-optimised at every kernel's first compile, which also had to wait for them to be compiled.
`compile_ahead.py` overlaps what is left with the command's checks, on a second core.

Sizes as constants: the kernel is compiled for each robot size, n DOFs and m cables being literal types of its
signature (`kernel_specialisation`), and every loop of the stage takes its bound from an array the kernel
allocates at those sizes, so the compiler unrolls the n×n algebra and the per-cable loops (ICaSbot run 0.045 s
-> 0.027 s; planar bar 0.044 s -> 0.025 s). The cable kinematics keeps its runtime loops: inlined and unrolled it
made the stage slower (0.060 s), its code too large.
"""

import hashlib
import os
import shutil
import tempfile
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numba
from numba import cfunc, njit
from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import PassManager
from numba.core.typed_passes import NopythonRewrites

_PACKAGE_ROOT = Path(__file__).resolve().parent
COMPILED_MODULES = (
    "jit.py",
    "closed_loop.py",
    "kernel_arrays.py",
    "stage.py",
    "step_monitors.py",
    "controllers/smc.py",
    "robot/distribution/__init__.py",
    "robot/distribution/closed_form.py",
    "robot/distribution/common.py",
    "robot/distribution/later_stages.py",
    "robot/distribution/least_squares.py",
    "robot/distribution/quadratic.py",
    "robot/dynamics.py",
    "robot/kinematics.py",
    "robot/linalg.py",
    "robot/motors.py",
    "unowned.py",
)
"""The package's modules that hold compiled code, or the tuples it takes (whose field order its signature does
not capture), relative to the package root."""


def _source_fingerprint() -> str:
    digest = hashlib.sha256(numba.__version__.encode())
    for module in COMPILED_MODULES:
        digest.update((_PACKAGE_ROOT / module).read_bytes())
    return digest.hexdigest()[:16]


CACHE_ENVIRONMENT_VARIABLE = "CABLEBOT_CACHE_DIR"


def _cache_directory() -> Path:
    """`$CABLEBOT_CACHE_DIR/numba-<fingerprint>` when set, else `cablebot_cli/__pycache__/numba-<fingerprint>`,
    or a user cache directory where the package is read-only."""
    name = f"numba-{_source_fingerprint()}"
    if os.environ.get(CACHE_ENVIRONMENT_VARIABLE):
        return Path(os.environ[CACHE_ENVIRONMENT_VARIABLE]) / name
    beside_package = _PACKAGE_ROOT / "__pycache__"
    if os.access(_PACKAGE_ROOT, os.W_OK):
        return beside_package / name
    user_cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "cablebot"
    return user_cache / name if os.access(user_cache.parent, os.W_OK) else Path(tempfile.gettempdir()) / "cablebot" / name


def _remove_stale_caches(current: Path) -> None:
    """Delete the caches of earlier sources beside the current one: nothing can load them any more."""
    if current.exists():
        return
    for stale in current.parent.glob("numba-*"):
        shutil.rmtree(stale, ignore_errors=True)


KERNEL_CACHE_DIRECTORY = _cache_directory()
_remove_stale_caches(KERNEL_CACHE_DIRECTORY)
numba.config.CACHE_DIR = str(KERNEL_CACHE_DIRECTORY)

_FUSED_MULTIPLY_ADD = {"contract"}


class _Pipeline(CompilerBase):
    """numba's nopython pipeline without its after-typing rewrites (string-literal indexing and the fusion of array
    expressions), which this package's compiled code has no use for: they only scanned its IR, 0.8 s of the ICaSbot
    kernel's first compile and 1.2 s of the 8-cable one's (the machine code is the same: the kernel fingerprints of
    `benchmarks/kernel.py` are unchanged)."""

    def define_pipelines(self) -> list:
        pipeline = PassManager("cablebot")
        pipeline.passes.extend(DefaultPassBuilder.define_untyped_pipeline(self.state).passes)
        typed = DefaultPassBuilder.define_typed_pipeline(self.state).passes
        pipeline.passes.extend(entry for entry in typed if entry[0] is not NopythonRewrites)
        pipeline.passes.extend(DefaultPassBuilder.define_nopython_lowering_pipeline(self.state).passes)
        pipeline.finalize()
        return [pipeline]


_OPTIONS = {"cache": True, "error_model": "numpy", "fastmath": _FUSED_MULTIPLY_ADD, "pipeline_class": _Pipeline}

compiled = partial(njit, **_OPTIONS)
"""Decorator for a compiled function."""

compiled_inline = partial(njit, inline="always", **_OPTIONS)
"""Decorator for a small compiled helper that is inlined into its callers."""

compiled_nogil = partial(njit, nogil=True, **_OPTIONS)
"""Decorator for the kernel, which releases the GIL so that threads can run slices of a batch at once.
(numba's `parallel=True` would do the same with `prange`, but its parfor lowering doubles the one-time compile.)"""

compiled_c_callback = partial(cfunc, **_OPTIONS)
"""`compiled_c_callback(signature)(function)`: compile `function` into a C function of `signature` (a numba
signature of C types: integers, floats, pointers), called by its `address` (robot/distribution/later_stages.py)."""


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS reports one): the default thread count."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def kernel_specialisation(dof_count: int, cable_count: int) -> str:
    """The name of the compiled kernel that integrates n DOFs on m cables, "6x8": the kernel takes both sizes as
    compile-time constants, so each robot size compiles once."""
    return f"{dof_count}x{cable_count}"


KERNEL_DESCRIPTION = "the simulation kernel for this robot's size"
"""What the compile notice names when the closed loop's kernel compiles (`notify_before_compiling`)."""

_compile_notice: Callable[[str], None] | None = None


def notify_before_compiling(notice: Callable[[str], None] | None) -> None:
    """Have `notice(what)` called, once in this process, just before compiled code that is not cached compiles:
    the kernel of a robot size (`what` is KERNEL_DESCRIPTION) or code it calls (None: compile silently). The
    command line uses it to say why the first run takes a while."""
    global _compile_notice
    _compile_notice = notice


_compiling_elsewhere: dict[str, Callable[[], None]] = {}


def compiling_elsewhere(specialisation: str, wait: Callable[[], None]) -> None:
    """Register that another process is compiling the kernel of `specialisation` into the cache: the kernel calls
    `wait()` (once) before it compiles or loads that size, and then finds it cached instead of compiling it too."""
    _compiling_elsewhere[specialisation] = wait


def announce_compile(specialisation: str) -> None:
    """Called by the kernel before it compiles or loads `specialisation`: waits for a compile of it elsewhere
    (`compiling_elsewhere`), then gives the notice when it is not cached."""
    wait = _compiling_elsewhere.pop(specialisation, None)
    if wait is not None:
        wait()
    announce_compile_of(_kernel_name(specialisation), KERNEL_DESCRIPTION)


def announce_compile_of(name: str, what: str) -> None:
    """Give the notice of `notify_before_compiling` (once in this process), naming `what` compiles, before
    compiling the compiled code recorded as `name` (`mark_compiled_code_cached`), when it is not cached."""
    global _compile_notice
    if _compile_notice is not None and not compiled_code_is_cached(name):
        notice, _compile_notice = _compile_notice, None
        notice(what)


def kernel_cache_is_warm(specialisation: str) -> bool:
    """Whether the closed loop's kernel for `specialisation` (`closed_loop.kernel_specialisation`) of these exact
    sources is already on disk (`compiled_code_is_cached`)."""
    return compiled_code_is_cached(_kernel_name(specialisation))


def mark_kernel_cached(specialisation: str) -> None:
    """Record that the kernel for `specialisation` is compiled and cached (see `kernel_cache_is_warm`)."""
    mark_compiled_code_cached(_kernel_name(specialisation))


def compiled_code_is_cached(name: str) -> bool:
    """Whether the compiled code recorded as `name` (`mark_compiled_code_cached`) of these exact sources is already
    on disk. numba's cache index does not say which signatures it holds (not publicly), so the code's user leaves
    a marker of its own beside it once compiled (or has it compiled in this process, whatever the disk allows)."""
    return name in _marked_in_this_process or _marker(name).exists()


_marked_in_this_process: set[str] = set()


def mark_compiled_code_cached(name: str) -> None:
    """Record that the compiled code `name` (the kernel of a size, the statics of a kind of robot, the
    distribution's later stages) is compiled and cached: once per process, not at every call."""
    if name in _marked_in_this_process:
        return
    _marked_in_this_process.add(name)
    try:
        _marker(name).touch()
    except OSError:  # a read-only cache: the next run announces a compile that is not needed, nothing worse
        pass


def _kernel_name(specialisation: str) -> str:
    return f"kernel-{specialisation}"


def _marker(name: str) -> Path:
    return KERNEL_CACHE_DIRECTORY / f"{name}.cached"
