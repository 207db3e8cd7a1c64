# Tests of the host tools' readers, writers and plots, and of rollsim itself.

TESTS += test_riglog
test_riglog_SRCS := tests/test_riglog.c host-sim/riglog.c $(HOST_IO_SRCS) tests/harness.c

TESTS += test_paramfile
test_paramfile_SRCS := tests/test_paramfile.c host-sim/paramfile.c \
    $(HOST_IO_SRCS) $(MODEL_SRCS) tests/harness.c

TESTS += test_svgplot
test_svgplot_SRCS := tests/test_svgplot.c host-sim/svgplot.c host-sim/atomic_file.c tests/harness.c

TEST_SCRIPTS += tests/sim_cli.sh
TEST_SCRIPTS += tests/cli_faults.sh
TEST_SCRIPTS += tests/compare.sh
TEST_SCRIPTS += tests/trace_outputs.sh

TESTS += test_release_stats
test_release_stats_SRCS := tests/test_release_stats.c host-sim/release_stats.c \
    host-sim/model_errors.c $(MODEL_SRCS) tests/harness.c

TESTS += test_atomic_file
test_atomic_file_SRCS := tests/test_atomic_file.c host-sim/atomic_file.c tests/harness.c
