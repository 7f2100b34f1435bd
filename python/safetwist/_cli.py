"""The `safetwist` command of the installed package (pip install .; pyproject.toml).

The command-line program is the C++ binary installed inside the package
(safetwist/bin/safetwist, next to the extension); this entry point replaces itself with it
(exec: same process, arguments, standard streams and exit status). It tells the binary to
draw its figures with this Python and this package (SAFETWIST_PYTHON, SAFETWIST_SCRIPTS_DIR;
the binary's defaults are Debian's /usr/bin/python3 and the source tree), unless the caller
set them.
"""
import os
import pathlib
import sys


def binary():
    """The path of the C++ command-line program of this package."""
    return pathlib.Path(__file__).resolve().parent / "bin" / "safetwist"


def main():
    program = binary()
    if not program.is_file():
        sys.exit(f"safetwist: error: the command-line program {program} is missing; this "
                 "copy of the package was not installed with `pip install .`")
    environment = dict(os.environ)
    environment.setdefault("SAFETWIST_PYTHON", sys.executable)
    # The directory holding this package, for the figures' `python -m safetwist.plot`.
    package_parent = pathlib.Path(__file__).resolve().parents[1]
    environment.setdefault("SAFETWIST_SCRIPTS_DIR", str(package_parent))
    os.execve(program, [sys.argv[0], *sys.argv[1:]], environment)


if __name__ == "__main__":
    main()
