"""The C++ toolchain behind the compiled timing: find a compiler, build and run the paper's listing, probe its arithmetic.

The Section III timing (:mod:`pchip.study.timing`) times the paper's own C++
(``pchip/study/csrc/paper_listing.cpp``) under several builds.  What a build
needs from the machine lives here, apart from the timing experiments:

* :func:`compiler` finds one ($CXX, else g++, c++, clang++);
* :func:`build_listing` and :func:`run_listing` compile the listing with
  given flags and feed it parameter sets;
* :func:`multilib_missing` says whether 32-bit x86 programs can be built and
  run here (and, where not, how to get a toolchain that can);
* :func:`floating_point` says which unit a build's own arithmetic runs on
  (``__FLT_EVAL_METHOD__`` and the x87 / SSE instructions of its assembly).
"""
from __future__ import annotations

import os
import platform
import re
import shutil
import subprocess
from importlib import resources
from pathlib import Path

import numpy as np

__all__ = ["LISTING", "BASELINE_FLAGS", "MULTILIB_HOWTO", "compiler", "build_listing", "run_listing",
           "multilib_missing", "floating_point"]

#: The paper's C++ listings (package data).
LISTING = resources.files(__package__) / "csrc" / "paper_listing.cpp"

#: The headline build's flags (with -std=c++11): -O2 for the compiler's
#: default target, baseline x86-64 on x86-64 (SSE2, no FMA contraction).
BASELINE_FLAGS = ("-O2",)

#: What a row says when the 32-bit builds cannot be made.
MULTILIB_HOWTO = ("not built: this C++ compiler cannot build 32-bit x86 programs; install a multilib "
                  "toolchain (Debian/Ubuntu: apt-get install g++-multilib)")


def compiler():
    """The C++ compiler used for the listing ($CXX, else g++, else c++), or None."""
    for name in (os.environ.get("CXX"), "g++", "c++", "clang++"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def _first_line(text):
    return (text.strip().splitlines() or ["no message"])[0]


def build_listing(directory, flags=BASELINE_FLAGS):
    """Compile the paper's listing into ``directory`` with ``flags`` (and -std=c++11);
    returns the executable's path."""
    cxx = compiler()
    if cxx is None:
        raise OSError("no C++ compiler found (set CXX): the compiled timing needs one")
    exe = Path(directory) / "paper_listing"
    source = Path(directory) / "paper_listing.cpp"
    source.write_text(LISTING.read_text())
    done = subprocess.run([cxx, *flags, "-std=c++11", "-o", str(exe), str(source)],
                          capture_output=True, text=True)
    if done.returncode:
        raise OSError(f"compiling the paper's listing with {cxx} {' '.join(flags)} failed "
                      f"(exit {done.returncode}): {_first_line(done.stderr)}")
    return exe


def _as_text(params):
    return "\n".join(" ".join(repr(float(v)) for v in row) for row in params) + "\n"


def run_listing(exe, mode, params, calls=None):
    """Run the compiled listing; returns its stdout split into floats."""
    args = [str(exe), mode] + ([str(int(calls))] if calls is not None else [])
    out = subprocess.run(args, input=_as_text(params), capture_output=True, text=True, check=True)
    return np.array(out.stdout.split(), dtype=float)


#: A trivial program that needs what the listing needs (libstdc++, libm, stdio).
_PROBE = """#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>
int main(int argc, char **){
    std::vector<double> v(1, std::pow(2., argc));
    auto t = std::chrono::steady_clock::now();
    (void)t;
    std::printf("%g\\n", v[0]);
    return 0;
}
"""


def _on_x86():
    return platform.machine().lower() in ("x86_64", "amd64", "i386", "i686", "x86")


def _error_line(text):
    """The compiler's first line that names an error (else its first line)."""
    lines = text.strip().splitlines() or ["no message"]
    return next((line for line in lines if "error" in line.lower() or "cannot find" in line.lower()), lines[0])


def multilib_missing(directory, cxx=None):
    """None when ``cxx`` builds and runs a trivial 32-bit (-m32) C++ program here;
    else (the one-line how-to-get-it, the reason) for the rows that need one."""
    cxx = cxx or compiler()
    if not _on_x86():
        return ("not built: the 32-bit x86 builds need an x86 machine", f"this is {platform.machine()}")
    source, exe = Path(directory) / "probe_m32.cpp", Path(directory) / "probe_m32"
    source.write_text(_PROBE)
    done = subprocess.run([cxx, "-m32", "-std=c++11", "-o", str(exe), str(source)],
                          capture_output=True, text=True)
    if done.returncode:
        return MULTILIB_HOWTO, (f"{Path(cxx).name} -m32 (exit {done.returncode}): "
                                f"{_error_line(done.stderr + done.stdout)}")
    try:
        ran = subprocess.run([str(exe)], capture_output=True, text=True)
        failure = f"exit {ran.returncode}: {_error_line(ran.stderr)}" if ran.returncode else None
    except OSError as error:
        failure = str(error)
    if failure:
        return ("not built: this machine cannot run 32-bit x86 programs (a kernel without IA-32 emulation)",
                f"running a -m32 program failed ({failure})")
    return None


#: x87 and scalar SSE arithmetic (double and single) in AT&T or Intel syntax.
_X87 = re.compile(r"^\s*f(add|sub|subr|mul|div|divr)[pls]?\b|^\s*fsqrt\b", re.MULTILINE)
_SSE = re.compile(r"^\s*v?(add|sub|mul|div|sqrt)s[sd]\b|^\s*v?f(n?)m(add|sub)\d*s[sd]\b", re.MULTILINE)


def floating_point(directory, flags, cxx=None):
    """Which unit the build's own arithmetic runs on: the compiler's __FLT_EVAL_METHOD__
    (2: x87 extended precision; 0: each operation rounded to double) and the
    x87 and SSE arithmetic instructions in the listing's assembly.  (The C
    library's pow, atan2, cos and sin are the library's, whatever the flags.)"""
    cxx = cxx or compiler()
    macros = subprocess.run([cxx, *flags, "-std=c++11", "-dM", "-E", "-x", "c++", os.devnull],
                            capture_output=True, text=True, check=True).stdout
    found = re.search(r"#define __FLT_EVAL_METHOD__ (-?\d+)", macros)
    eval_method = int(found.group(1)) if found else None
    if not _on_x86():          # other instruction sets spell their own arithmetic fadd, fmul ...
        return {"unit": platform.machine(), "flt_eval_method": eval_method,
                "x87_arithmetic_instructions": None, "sse_arithmetic_instructions": None}
    source, assembly = Path(directory) / "paper_listing.cpp", Path(directory) / "paper_listing.s"
    source.write_text(LISTING.read_text())
    subprocess.run([cxx, *flags, "-std=c++11", "-S", "-o", str(assembly), str(source)],
                   capture_output=True, text=True, check=True)
    text = assembly.read_text()
    x87, sse = len(_X87.findall(text)), len(_SSE.findall(text))
    unit = "x87" if x87 and not sse else "SSE" if sse and not x87 else "mixed" if x87 else "none found"
    return {"unit": unit, "flt_eval_method": eval_method,
            "x87_arithmetic_instructions": x87, "sse_arithmetic_instructions": sse}
