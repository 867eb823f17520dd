"""CasADi functions compiled to C once and kept in a disk cache.

Frame: none (numerics).

CasADi's virtual machine evaluates the per-point derivatives of the lap-time problem
four to eight times slower than the same functions generated as C and compiled
(measured on the FSAE car: the point Hessian over 308 points 52 ms against 8 ms). CasADi
generates the C (``CodeGenerator``); this module compiles it with the system's C
compiler into a shared library named by a hash of the source and the flags, and loads
the functions back with ``casadi.external``. A second build of the same car finds the
library and pays nothing; a changed car is a new hash. Compiling is atomic (a temporary
file renamed into place), so processes of a study can share the cache.

The cache is the folder ``$FSAE_MBS_CACHE`` names (as for the tyre tables; ``off``: a
temporary folder, removed once loaded), else ``$XDG_CACHE_HOME/fsae_mbs/ocp`` (default
``~/.cache/fsae_mbs/ocp``), and the compiler ``$CC`` or the first of ``cc``, ``gcc`` and
``clang`` on the PATH. Without one (or when compiling fails) the functions are returned
as they are, with a warning that says why: the solve is the same, only slower.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import uuid
import warnings
from pathlib import Path

import casadi as ca

from fsae_mbs._cache import cache_folder

#: Compiler flags: -O1 compiles the FSAE car's functions in about 6 s and runs them
#: within 15 % of -O2, which takes 9 s.
FLAGS = ("-O1", "-shared", "-fPIC")
COMPILE_TIMEOUT_S = 600.0
#: Libraries kept in the cache (the most recently built): every set-up is a new library,
#: since the car's numbers are constants in the code (about 0.3 MB each for an FSAE car).
MAX_LIBRARIES = 64


def compiler() -> str | None:
    """The C compiler to use, or None when there is none."""
    if os.environ.get("CC"):
        return os.environ["CC"]
    return next((c for c in ("cc", "gcc", "clang") if shutil.which(c)), None)


def compiled(functions: list[ca.Function], prefix: str = "fsae_mbs") -> list[ca.Function]:
    """The functions compiled to C (from the cache when built before).

    Parameters
    ----------
    functions : list of casadi.Function
        Functions with distinct names (they become the C symbols).
    prefix : str
        Start of the library's file name.

    Returns
    -------
    list of casadi.Function
        ``casadi.external`` functions of the same names, in order; the given functions
        themselves when no compiler is found or compiling fails (with a warning).
    """
    generator = ca.CodeGenerator(f"{prefix}.c")
    for function in functions:
        generator.add(function)
    source = generator.dump()
    cc = compiler()
    key = hashlib.sha256("\n".join((source, ca.__version__, *FLAGS)).encode()).hexdigest()
    folder = cache_folder("ocp")
    scratch = None if folder else tempfile.TemporaryDirectory(prefix="fsae_mbs_")
    library = Path(folder or scratch.name) / f"{prefix}_{key[:20]}.so"
    try:
        if not library.is_file():
            if cc is None:
                raise RuntimeError("no C compiler found (set CC, or install gcc)")
            _compile(source, library, cc)
            _prune(library.parent, keep=library)
        # finite differences only so that nlpsol can build (and never call) derivatives
        # of functions whose exact derivatives it is given separately
        options = {"enable_fd": True}
        return [ca.external(f.name(), str(library), options) for f in functions]
    except (OSError, RuntimeError, subprocess.SubprocessError) as error:
        warnings.warn(
            f"compiling {', '.join(f.name() for f in functions)} to C failed ({error}); "
            "they run in CasADi's virtual machine (same results, slower)",
            RuntimeWarning,
            stacklevel=2,
        )
        return list(functions)
    finally:
        if scratch is not None:
            scratch.cleanup()  # the loaded library stays mapped


def _prune(folder: Path, keep: Path) -> None:
    """Remove the oldest libraries beyond :data:`MAX_LIBRARIES` (a loaded one stays
    mapped). Best effort: another process may be pruning the same folder."""
    try:
        libraries = sorted(folder.glob("*.so"), key=lambda path: path.stat().st_mtime)
        for old in libraries[: max(len(libraries) - MAX_LIBRARIES, 0)]:
            if old != keep:
                old.unlink(missing_ok=True)
    except OSError:
        pass


def _compile(source: str, library: Path, cc: str) -> None:
    """Compile ``source`` into ``library`` atomically."""
    library.parent.mkdir(parents=True, exist_ok=True)
    stem = library.parent / f".{library.stem}.{os.getpid()}.{uuid.uuid4().hex}"
    c_file, partial = stem.with_suffix(".c"), stem.with_suffix(".so")
    c_file.write_text(source)
    try:
        run = subprocess.run(
            [*cc.split(), *FLAGS, "-o", str(partial), str(c_file)],
            capture_output=True,
            text=True,
            timeout=COMPILE_TIMEOUT_S,
        )
        if run.returncode != 0:
            raise RuntimeError(f"{cc} exited with {run.returncode}: {run.stderr.strip()[:500]}")
        os.replace(partial, library)
    finally:
        c_file.unlink(missing_ok=True)
        partial.unlink(missing_ok=True)
