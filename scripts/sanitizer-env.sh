# Sourced by scripts/test-sanitize.sh and scripts/fuzz.sh: how the sanitizer runtimes report.
# Any report fails the run: UBSan aborts at the first report (the build also disables recovery), ASan always
# does, and LeakSanitizer fails the process at exit. Suppressions name third-party code only (see the files).
GRASPBENCH_SANITIZER_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/../tests/sanitizers" && pwd)"
export ASAN_OPTIONS="detect_leaks=1:strict_init_order=1:check_initialization_order=1:detect_odr_violation=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$GRASPBENCH_SANITIZER_DIR/ubsan.supp${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$GRASPBENCH_SANITIZER_DIR/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
