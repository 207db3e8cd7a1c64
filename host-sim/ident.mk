# Identification, residual tracing and truth data: rollsim identify, trace, synth.
IDENT_SRCS := $(addprefix host-sim/ident/,linalg.c smooth.c eqerr.c sim.c outerr.c candidates.c \
    fit.c residual.c report.c logs.c cli.c identify.c synth.c trace.c trace_start.c \
    trace_select.c trace_report.c)
rollsim_SRCS += $(IDENT_SRCS)
