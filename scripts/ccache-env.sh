# Sourced by the Makefile's build scripts: the compiler cache. ccache keeps its objects outside the clone
# (~/.cache/ccache, or $CCACHE_DIR), and CCACHE_BASEDIR (the clone) makes the paths in each compile line
# relative, so a fresh clone of the same sources compiles nothing again. Without ccache everything still builds.
# Sets GRASPBENCH_CMAKE_LAUNCHER to the CMake flags that use it (empty without ccache).
GRASPBENCH_CMAKE_LAUNCHER=()
if command -v ccache >/dev/null 2>&1 && [ "${GRASPBENCH_CCACHE:-1}" != 0 ]; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
  # Three builds of the whole project (Release, sanitizers, fuzzing) with libtorch's heavy objects fit in 8 GB.
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-8G}"
  # The sanitizer and fuzzing builds carry debug info (-g), for which ccache would also hash the build folder's
  # absolute path: without this, every clone in another folder would miss.
  export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
  GRASPBENCH_CMAKE_LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
