# Tests of the host tools' readers, writers and plots, and of rollsim itself.
HOST_IO_SRCS := host-sim/numtext.c host-sim/textlines.c host-sim/atomic_file.c

TESTS += test_riglog
test_riglog_SRCS := tests/test_riglog.c host-sim/riglog.c $(HOST_IO_SRCS) tests/harness.c

TESTS += test_paramfile
test_paramfile_SRCS := tests/test_paramfile.c host-sim/paramfile.c $(HOST_IO_SRCS) $(MODEL_SRCS) \
    tests/harness.c

TESTS += test_svgplot
test_svgplot_SRCS := tests/test_svgplot.c host-sim/svgplot.c host-sim/atomic_file.c tests/harness.c
